import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { crc32, zip, dataUrlBytes, toBytes } from '../js/zip.js';

test('crc32 of known strings', () => {
  assert.equal(crc32(toBytes('hello')), 0x3610a686);
  assert.equal(crc32(toBytes('')), 0);
  assert.equal(crc32(toBytes('The quick brown fox jumps over the lazy dog')), 0x414fa339);
});

test('zip: entries, sizes and the central directory as an unzip tool reads them', () => {
  const z = zip([{ name: 'a.csv', data: '# job_id: x\nt,y\n0,1\n' }, { name: 'fig/b.svg', data: new Uint8Array([60, 115, 118, 103, 62]) }], new Date(2026, 0, 2, 3, 4, 6));
  const v = new DataView(z.buffer);
  assert.equal(v.getUint32(0, true), 0x04034b50);
  const end = z.length - 22;
  assert.equal(v.getUint32(end, true), 0x06054b50);
  assert.equal(v.getUint16(end + 10, true), 2);
  // Python's zipfile (an outside reader) lists and checks the archive when it is there
  let py = '';
  try { py = execFileSync('python3', ['--version'], { encoding: 'utf8' }); } catch { return; }
  if (!py) return;
  const dir = mkdtempSync(join(tmpdir(), 'zip-'));
  try {
    writeFileSync(join(dir, 't.zip'), z);
    const out = execFileSync('python3', ['-c', 'import zipfile,sys; z=zipfile.ZipFile(sys.argv[1]); assert z.testzip() is None; print(",".join(z.namelist())); print(z.read("a.csv").decode())', join(dir, 't.zip')], { encoding: 'utf8' });
    assert.match(out, /^a\.csv,fig\/b\.svg\n# job_id: x\nt,y\n0,1/);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('dataUrlBytes: base64 and percent-encoded data URLs', () => {
  assert.deepEqual([...dataUrlBytes('data:image/png;base64,iVBORw==')], [0x89, 0x50, 0x4e, 0x47]);
  assert.equal(new TextDecoder().decode(dataUrlBytes('data:image/svg+xml,%3Csvg%3E%C3%A9')), '<svg>é');
});
