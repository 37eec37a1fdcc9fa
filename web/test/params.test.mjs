import { test } from 'node:test';
import assert from 'node:assert/strict';
import { paramSchema, schemaDefaults, unitOf, labelWithUnit, numberBounds, inputBounds, rangeText, rangeProblem, choiceOptions, fieldProblem } from '../js/params.js';

// The forms the server publishes (api/param_table.hpp, api/validate.hpp number_schema).
const schema = {
  type: 'object',
  properties: {
    step_deg: { type: 'number', minimum: 0.1, maximum: 90, default: 1, 'x-unit': 'deg' },
    count: { type: 'integer', minimum: 1, maximum: 3, default: 3 },
    sample_dt_s: { type: 'number', minimum: 0, maximum: 1, anyOf: [{ enum: [0] }, { minimum: 0.001 }], default: 0, 'x-unit': 's' },
    actuator_b: { type: 'number', minimum: -1e4, maximum: 1e4, anyOf: [{ maximum: -0.001 }, { minimum: 0.001 }], default: 1 },
    axis: { type: 'string', enum: ['roll', 'pitch'], default: 'roll' },
    joint_z: { type: 'number', minimum: 0.3, maximum: 2, 'x-unit': 'ft' },
  },
};

test('defaults, units and bounds come from the schema', () => {
  assert.deepEqual(schemaDefaults(schema), { step_deg: 1, count: 3, sample_dt_s: 0, actuator_b: 1, axis: 'roll' });
  assert.deepEqual(schemaDefaults(null), {});
  assert.deepEqual(paramSchema(schema, 'nope'), {});
  assert.equal(unitOf(paramSchema(schema, 'step_deg')), 'deg');
  assert.equal(labelWithUnit('Step', paramSchema(schema, 'step_deg')), 'Step (deg)');
  assert.equal(labelWithUnit('Eigenvalues', paramSchema(schema, 'count')), 'Eigenvalues');
  assert.deepEqual(inputBounds(paramSchema(schema, 'joint_z')), { min: '0.3', max: '2' });
  assert.deepEqual(inputBounds({}), {});
  assert.deepEqual(numberBounds(paramSchema(schema, 'sample_dt_s')), { min: 0, max: 1, minAbs: 0.001, zeroAllowed: true });
  assert.deepEqual(numberBounds(paramSchema(schema, 'actuator_b')), { min: -1e4, max: 1e4, minAbs: 0.001, zeroAllowed: false });
});

test('range problems in plain words, as the server checks them', () => {
  const p = (key, v, label = key) => rangeProblem(paramSchema(schema, key), v, label);
  assert.equal(p('step_deg', 1), '');
  assert.equal(p('step_deg', 0.1), '');
  assert.equal(p('step_deg', 0.05, 'The roll step'), 'The roll step must be a number between 0.1 and 90 deg.');
  assert.equal(p('count', 2.5, 'The count'), 'The count must be a whole number between 1 and 3.');
  assert.equal(p('count', 3), '');
  assert.equal(p('sample_dt_s', 0), '');
  assert.equal(p('sample_dt_s', 0.0005, 'dt'), 'dt must be a number between 0 and 1 s: either 0 or at least 0.001 in magnitude.');
  assert.equal(p('actuator_b', 0, 'b'), 'b must be a number between -10000 and 10000, at least 0.001 in magnitude.');
  assert.equal(p('actuator_b', -2), '');
  assert.match(p('joint_z', NaN, 'z'), /z must be a number between 0.3 and 2 ft/);
  assert.equal(rangeText({ minimum: 0 }), 'at least 0');
  assert.equal(rangeProblem({}, 1e300, 'x'), ''); // nothing declared: any finite number
});

test('choice options: the schema\'s values, labelled', () => {
  assert.deepEqual(choiceOptions(paramSchema(schema, 'axis'), { roll: 'Roll (x_O)' }), [{ value: 'roll', label: 'Roll (x_O)' }, { value: 'pitch', label: 'pitch' }]);
  assert.deepEqual(choiceOptions({}, { a: 'A' }), [{ value: 'a', label: 'A' }]);
});

test('fieldProblem: empty, not a number, a fraction for a whole number, out of range; never rounds', () => {
  const count = schema.properties.count;
  assert.match(fieldProblem(count, '', 'Modes'), /Modes is empty: enter a whole number between 1 and 3/);
  assert.match(fieldProblem(count, 'abc', 'Modes'), /must be a whole number/);
  assert.match(fieldProblem(count, '2.5', 'Modes'), /must be a whole number \(2\.5 is not\) between 1 and 3/);
  assert.match(fieldProblem(count, '4', 'Modes'), /between 1 and 3/);
  assert.equal(fieldProblem(count, '3', 'Modes'), '');
  assert.equal(fieldProblem(schema.properties.step_deg, ' 2.5 ', 'Step'), '');
  assert.match(fieldProblem(schema.properties.sample_dt_s, '0.0001', 'dt'), /either 0 or at least 0.001/);
  assert.equal(fieldProblem(schema.properties.sample_dt_s, '0', 'dt'), '');
});
