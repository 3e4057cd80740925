// Runs the Khronos glTF-Validator on glTF files and prints, per file, its issue counts and every
// issue. Exit code 0 when no file has an error or a warning, 1 when one has, 2 when the tools
// or a file cannot be read. Infos and hints are printed and allowed.
//
//   node tests/js/validate_gltf.mjs [--json] FILE.glb|FILE.gltf ...
//
// The tools are the npm packages scripts/setup-js-tools installs into a folder of the build;
// TRAJEX_JS_TOOLS names that folder (default: build/release/js-tools).

import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import path from 'node:path';

const toolsDir = process.env.TRAJEX_JS_TOOLS || 'build/release/js-tools';
let validator;
try {
  validator = createRequire(path.resolve(toolsDir, 'package.json'))('gltf-validator');
} catch (e) {
  console.error(`validate_gltf: no gltf-validator in ${toolsDir} (run scripts/setup-js-tools): ${e.message}`);
  process.exit(2);
}

const args = process.argv.slice(2);
const json = args[0] === '--json';
const files = json ? args.slice(1) : args;
if (files.length === 0) {
  console.error('usage: node validate_gltf.mjs [--json] FILE.glb|FILE.gltf ...');
  process.exit(2);
}

const severities = ['error', 'warning', 'info', 'hint'];
let failed = false;
const reports = [];
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`validate_gltf: ${file}: ${e.message}`);
    process.exit(2);
  }
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // every issue
    // Files trajex writes are self-contained; an external reference is itself a failure.
    externalResourceFunction: (uri) => Promise.reject(`external resource ${uri} not allowed`),
  });
  const issues = report.issues;
  const counts = {
    error: issues.numErrors, warning: issues.numWarnings, info: issues.numInfos,
    hint: issues.numHints,
  };
  failed ||= counts.error > 0 || counts.warning > 0;
  reports.push({ file, validatorVersion: report.validatorVersion, counts, messages: issues.messages });
  if (!json) {
    console.log(`${file}: ${counts.error} errors, ${counts.warning} warnings, ${counts.info} infos, ` +
                `${counts.hint} hints (glTF-Validator ${report.validatorVersion})`);
    for (const m of issues.messages)
      console.log(`  ${severities[m.severity]} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  }
}
if (json) console.log(JSON.stringify(reports, null, 2));
process.exit(failed ? 1 : 0);
