// SPDX-License-Identifier: GPL-3.0-or-later
// `triangle -rpqa NAME.1` with Triangle compiled to WebAssembly (npm triangle-wasm), for
// tests/python/test_triangle.py.
//
// The wrapper exposes Triangle's library call triangulate(switches, in, out) on in-memory
// arrays only: it reads no files. So this script does what the executable's file reader
// does for -rpqa: the vertices and segments (and holes, regions) from NAME.1.poly, the
// triangles from NAME.1.ele, the area bound of each triangle from NAME.1.area; then it
// calls triangulate with the switches "rpqa" (plus "z" for 0-based arrays, "Q" quiet) and
// writes the refined mesh as the executable would, NAME.2.node and NAME.2.ele.
// Two gaps of the wrapper (1.0.0) are worked around: it never sets numberofcorners of an
// input, which -r needs (3); and its Emscripten loader fetches the .wasm as a URL whenever
// the global fetch exists (Node 18 and later), which fails for a file path, so the script
// removes fetch and the loader reads the file.
//
// Usage: node triangle_refine.js MODULE_DIR NAME.1 [MIN_ANGLE]
//   MODULE_DIR: the folder holding node_modules/triangle-wasm
//   prints one JSON line {"points", "triangles", "switches"}.
'use strict';
const fs = require('fs');
const path = require('path');

const [moduleDir, base, minAngle] = process.argv.slice(2);
if (!moduleDir || !base) {
  console.error('usage: node triangle_refine.js MODULE_DIR NAME.1 [MIN_ANGLE]');
  process.exit(2);
}
const Triangle = require(path.join(path.resolve(moduleDir), 'node_modules', 'triangle-wasm'));

/// The records of a Triangle file: non-blank lines without '#' comments, as number arrays.
function records(file) {
  return fs.readFileSync(file, 'utf8').split(/\r?\n/)
    .map((line) => line.replace(/#.*/, '').trim())
    .filter((line) => line.length > 0)
    .map((line) => line.split(/\s+/).map(Number));
}

// NAME.1.poly: "<n> 2 <attributes> <markers>", n vertices, "<s> <markers>", s segments,
// "<h>", h holes, optional "<r>", r regions. delfs writes every vertex in the .poly.
const poly = records(base + '.poly');
let at = 0;
const [n, dim, nattr, nmark] = poly[at++];
if (dim !== 2 || n === 0) throw new Error(base + '.poly: expected a 2D node section with vertices');
const first = n > 0 ? poly[at][0] : 0;  // numbering base: the first vertex id
const pointlist = [];
const pointmarkerlist = [];
for (let i = 0; i < n; ++i, ++at) {
  pointlist.push(poly[at][1], poly[at][2]);
  if (nmark > 0) pointmarkerlist.push(poly[at][3 + nattr]);
}
const [ns, smark] = poly[at++];
const segmentlist = [];
const segmentmarkerlist = [];
for (let i = 0; i < ns; ++i, ++at) {
  segmentlist.push(poly[at][1] - first, poly[at][2] - first);
  if (smark > 0) segmentmarkerlist.push(poly[at][3]);
}
const holelist = [];
const nh = at < poly.length ? poly[at++][0] : 0;
for (let i = 0; i < nh; ++i, ++at) holelist.push(poly[at][1], poly[at][2]);
const regionlist = [];
const nr = at < poly.length ? poly[at++][0] : 0;
for (let i = 0; i < nr; ++i, ++at) regionlist.push(poly[at][1], poly[at][2], poly[at][3], poly[at][4]);

// NAME.1.ele: "<t> 3 0", then "id a b c"; NAME.1.area: "<t>", then "id max_area".
const ele = records(base + '.ele');
const trianglelist = [];
for (let i = 1; i <= ele[0][0]; ++i) trianglelist.push(ele[i][1] - first, ele[i][2] - first, ele[i][3] - first);
const area = records(base + '.area');
if (area[0][0] !== ele[0][0]) throw new Error(base + '.area: its count differs from ' + base + '.ele');
const trianglearealist = [];
for (let i = 1; i <= area[0][0]; ++i) trianglearealist.push(area[i][1]);

delete globalThis.fetch;
const switches = 'rpzq' + (minAngle || '') + 'aQ';
Triangle.init(path.join(path.resolve(moduleDir), 'node_modules', 'triangle-wasm', 'triangle.out.wasm')).then(() => {
  const data = { pointlist, trianglelist, trianglearealist, segmentlist };
  if (pointmarkerlist.length) data.pointmarkerlist = pointmarkerlist;
  if (segmentmarkerlist.length) data.segmentmarkerlist = segmentmarkerlist;
  if (holelist.length) data.holelist = holelist;
  if (regionlist.length) data.regionlist = regionlist;
  const input = Triangle.makeIO(data);
  input.arr[10] = 3;  // numberofcorners (see the header comment)
  const output = Triangle.makeIO();
  Triangle.triangulate(switches, input, output);

  const out = base.replace(/\.1$/, '') + '.2';
  const points = output.pointlist;
  const tris = output.trianglelist;
  const np = output.numberofpoints, nt = output.numberoftriangles, corners = output.numberofcorners;
  let node = `${np} 2 0 0\n`;
  for (let i = 0; i < np; ++i) node += `${i + first} ${points[2 * i]} ${points[2 * i + 1]}\n`;
  let elems = `${nt} 3 0\n`;
  for (let i = 0; i < nt; ++i) {
    elems += `${i + first} ${tris[corners * i] + first} ${tris[corners * i + 1] + first} ${tris[corners * i + 2] + first}\n`;
  }
  fs.writeFileSync(out + '.node', node);
  fs.writeFileSync(out + '.ele', elems);
  console.log(JSON.stringify({ points: np, triangles: nt, switches }));
  Triangle.freeIO(input, true);
  Triangle.freeIO(output);
});
