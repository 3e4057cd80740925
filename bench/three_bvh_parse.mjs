// The peer of trajex's BVH reading in scripts/bench: three.js's BVHLoader under node, as a
// three.js user parses a BVH they already hold as text. Prints the median parse time of RUNS
// runs, in seconds, and the frames and bones three.js found (so a failed parse cannot pass for
// a fast one).
//
//   node bench/three_bvh_parse.mjs FILE.bvh [RUNS]
//
// TRAJEX_JS_TOOLS names the folder scripts/setup-js-tools installed three into.

import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { performance } from 'node:perf_hooks';
import { pathToFileURL } from 'node:url';

const toolsDir = process.env.TRAJEX_JS_TOOLS || 'build/release/js-tools';
const module = (p) => pathToFileURL(path.resolve(toolsDir, 'node_modules', p)).href;
const { BVHLoader } = await import(module('three/examples/jsm/loaders/BVHLoader.js'));

const [file, runsArgument] = process.argv.slice(2);
const runs = Number(runsArgument ?? 3);
const text = await readFile(file, 'utf8');
const times = [];
let result;
for (let i = 0; i < runs; ++i) {
  const start = performance.now();
  result = new BVHLoader().parse(text);
  times.push((performance.now() - start) / 1e3);
}
times.sort((a, b) => a - b);
const track = result.clip.tracks[0];
console.log(JSON.stringify({
  seconds: times[Math.floor(times.length / 2)],
  bones: result.skeleton.bones.length,
  frames: track.times.length,
}));
