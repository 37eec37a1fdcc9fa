// The dashboard's views, in navigation order. Adding a view (control, ...)
// is one module in this folder plus one line here; the shell does not change.
import model from './model.js';
import tables from './tables.js';
import stability from './stability.js';
import maneuver from './maneuver.js';
import studies from './studies.js';
import jobs from './jobs.js';

export default [model, tables, stability, maneuver, studies, jobs];
