// Job parameters as the server declares them (pure: no DOM, unit-tested in web/test/): each
// kind's params_schema in /api/presets carries every parameter's default, range, enum values and
// unit (x-unit), so the views read them here instead of restating them.

const num = (x) => typeof x === 'number' && Number.isFinite(x);

// The schema of one parameter (an empty object when the server does not declare it).
export function paramSchema(schema, key) {
  return schema?.properties?.[key] || {};
}

// Defaults of a kind's params_schema (or of an object parameter's): {name: default}
export function schemaDefaults(schema) {
  const out = {};
  for (const [k, v] of Object.entries(schema?.properties || {})) if (v && 'default' in v) out[k] = v.default;
  return out;
}

export const unitOf = (prop) => (typeof prop?.['x-unit'] === 'string' ? prop['x-unit'] : '');

// "Angle" + {x-unit: 'deg'} -> "Angle (deg)"
export function labelWithUnit(label, prop) {
  const u = unitOf(prop);
  return u ? `${label} (${u})` : label;
}

// The number bounds of a parameter: {min, max, minAbs, zeroAllowed} (undefined where none).
// minAbs/zeroAllowed come from the anyOf form of a magnitude bound ({maximum: -a} | {enum: [0]} | {minimum: a}).
export function numberBounds(prop) {
  const b = { min: num(prop?.minimum) ? prop.minimum : undefined, max: num(prop?.maximum) ? prop.maximum : undefined, minAbs: undefined, zeroAllowed: false };
  for (const alt of Array.isArray(prop?.anyOf) ? prop.anyOf : []) {
    if (num(alt?.minimum) && alt.minimum > 0) b.minAbs = alt.minimum;
    if (num(alt?.maximum) && alt.maximum < 0) b.minAbs = -alt.maximum;
    if (Array.isArray(alt?.enum) && alt.enum.includes(0)) b.zeroAllowed = true;
  }
  return b;
}

// min/max attributes of an <input type="number"> for the parameter (only those declared).
export function inputBounds(prop) {
  const { min, max } = numberBounds(prop);
  const out = {};
  if (min !== undefined) out.min = String(min);
  if (max !== undefined) out.max = String(max);
  return out;
}

// The words for a parameter's accepted values: "between -90 and 90 deg, at least 0.01 in magnitude"
export function rangeText(prop) {
  const { min, max, minAbs, zeroAllowed } = numberBounds(prop);
  const u = unitOf(prop);
  let s = min !== undefined && max !== undefined ? `between ${min} and ${max}` : min !== undefined ? `at least ${min}` : max !== undefined ? `at most ${max}` : 'finite';
  if (u) s += ` ${u}`;
  if (minAbs !== undefined) s += zeroAllowed ? `: either 0 or at least ${minAbs} in magnitude` : `, at least ${minAbs} in magnitude`;
  return s;
}

// A sentence for what is wrong with `value` for the parameter, or '' when the server accepts it.
export function rangeProblem(prop, value, label) {
  const integer = prop?.type === 'integer';
  const what = integer ? 'a whole number' : 'a number';
  if (!num(value) || (integer && !Number.isInteger(value))) return `${label} must be ${what} ${rangeText(prop)}.`;
  const { min, max, minAbs, zeroAllowed } = numberBounds(prop);
  const small = minAbs !== undefined && Math.abs(value) < minAbs && !(zeroAllowed && value === 0);
  if ((min !== undefined && value < min) || (max !== undefined && value > max) || small) return `${label} must be ${what} ${rangeText(prop)}.`;
  return '';
}

// Options of a choice parameter: the schema's enum values (in its order), labelled by `labels`
// (value -> text; values without a label show as themselves). Without a declared enum (an older
// server), the labelled values.
export function choiceOptions(prop, labels = {}) {
  const values = Array.isArray(prop?.enum) && prop.enum.length ? prop.enum : Object.keys(labels);
  return values.map((value) => ({ value, label: labels[value] ?? String(value) }));
}

// What is wrong with the text of a number field, or '' (the schema's range and type; a whole
// number is never rounded: "2.5" for an integer parameter is refused, not sent as 2 or 3).
export function fieldProblem(prop, text, label) {
  const t = String(text ?? '').trim();
  const integer = prop?.type === 'integer';
  if (t === '') return `${label} is empty: enter ${integer ? 'a whole number' : 'a number'} ${rangeText(prop)}.`;
  const v = Number(t);
  if (!Number.isFinite(v)) return `${label} must be ${integer ? 'a whole number' : 'a number'} ${rangeText(prop)}.`;
  if (integer && !Number.isInteger(v)) return `${label} must be a whole number (${t} is not) ${rangeText(prop)}.`;
  return rangeProblem(prop, v, label);
}
