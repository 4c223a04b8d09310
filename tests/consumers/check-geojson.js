// `missionc plan --format geojson` output checked by Mapbox's geojsonhint (RFC 7946 rules:
// member types, positions, geometry shapes, polygon winding), plus the feature counts the
// plan gives. Usage: node check-geojson.js PLAN.json FILE.geojson [PLAN.json FILE.geojson ...]
//
// The precision warning is off: it flags coordinates with more than 6 decimals (RFC 7946,
// 11.2, a size recommendation, not a rule), and missionc writes every number in its shortest
// round-trip form on purpose (the plan read back is the plan written). Every other message
// fails the check.
'use strict';

const fs = require('fs');
const geojsonhint = require('@mapbox/geojsonhint');

const OPTIONS = { precisionWarning: false, noDuplicateMembers: true };

function fail(message) {
  console.error(`geojson: ${message}`);
  process.exit(1);
}

// The validator must catch a broken document, or its silence proves nothing.
const broken = JSON.stringify({
  type: 'FeatureCollection',
  features: [{ type: 'Feature', properties: {}, geometry: { type: 'LineString', coordinates: [[2.4, 48.6]] } }],
});
if (geojsonhint.hint(broken, OPTIONS).length === 0) {
  fail('geojsonhint accepted a LineString of one position');
}

const args = process.argv.slice(2);
if (args.length === 0 || args.length % 2 !== 0) {
  fail('usage: node check-geojson.js PLAN.json FILE.geojson [...]');
}
for (let i = 0; i < args.length; i += 2) {
  const plan = JSON.parse(fs.readFileSync(args[i], 'utf8'));
  const file = args[i + 1];
  const text = fs.readFileSync(file, 'utf8');
  const problems = geojsonhint.hint(text, OPTIONS);
  for (const p of problems) {
    console.error(`${file}:${p.line === undefined ? '?' : p.line + 1}: ${p.message}`);
  }
  if (problems.length > 0) {
    fail(`${file}: ${problems.length} problem(s)`);
  }
  const doc = JSON.parse(text);
  if (doc.type !== 'FeatureCollection') {
    fail(`${file}: a ${doc.type}, not a FeatureCollection`);
  }
  const count = (kind) => doc.features.filter((f) => f.geometry.type === kind).length;
  const legs = plan.tours.reduce((n, t) => n + t.legs.length, 0) + (plan.reference ? 1 : 0);
  const [points, lines] = [count('Point'), count('LineString')];
  if (points !== plan.nodes.length || lines !== legs || doc.features.length !== points + lines) {
    fail(`${file}: ${points} points and ${lines} lines for ${plan.nodes.length} nodes and ${legs} legs`);
  }
  const positions = doc.features.reduce(
    (n, f) => n + (f.geometry.type === 'Point' ? 1 : f.geometry.coordinates.length),
    0,
  );
  console.log(`geojson: ${file}: valid, ${points} points, ${lines} lines, ${positions} positions`);
}
