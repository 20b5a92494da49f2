// Checks a Kubernetes Job manifest against the batch/v1 Job schema of the Kubernetes API (the
// OpenAPI schemas compiled into the npm package kubernetes-models; types, enums, required
// fields; its schemas allow other properties, so a misspelt optional field is not reported):
// the manifest given must be valid, and three broken copies of it (completions as a
// string, an unknown restartPolicy, a container without a name) must each be refused, so that a
// validator that accepts anything fails this check. Prints each verdict; exits 1 on any
// unexpected one.
const fs = require('fs');
const YAML = require('yaml');
const { Job } = require('kubernetes-models/batch/v1/Job');

function verdict(manifest) {
  try {
    new Job(manifest).validate();
    return null;
  } catch (e) {
    return e.message;
  }
}

const file = process.argv[2];
const docs = YAML.parseAllDocuments(fs.readFileSync(file, 'utf8'));
let bad = 0;
if (docs.length !== 1 || docs[0].errors.length > 0) {
  console.log(`${file}: expected one YAML document without errors, got ${docs.length}` +
              (docs.length ? `: ${docs[0].errors.join('; ')}` : ''));
  process.exit(1);
}
const job = docs[0].toJS();
if (job.apiVersion !== 'batch/v1' || job.kind !== 'Job') {
  console.log(`${file}: apiVersion/kind ${job.apiVersion}/${job.kind}, expected batch/v1 Job`);
  process.exit(1);
}
const error = verdict(job);
console.log(`${file}: ${error === null ? 'valid batch/v1 Job' : 'INVALID: ' + error}`);
if (error !== null) bad = 1;

const broken = {
  'completions as a string': (j) => { j.spec.completions = String(j.spec.completions); },
  'restartPolicy Sometimes': (j) => { j.spec.template.spec.restartPolicy = 'Sometimes'; },
  'a container without a name': (j) => { delete j.spec.template.spec.containers[0].name; },
};
for (const [what, edit] of Object.entries(broken)) {
  const copy = structuredClone(job);
  edit(copy);
  const e = verdict(copy);
  console.log(`  with ${what}: ${e === null ? 'ACCEPTED (the check cannot fail)' : 'refused: ' + e}`);
  if (e === null) bad = 1;
}
process.exit(bad);
