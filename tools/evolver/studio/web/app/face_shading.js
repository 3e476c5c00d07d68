// face_shading.js — how every view that draws a face shades it: the studio's generation
// grid, bank and editor, and the participant page (tools/evolver/participant/web/study.js;
// mien-evolver compiles this file in and serves or exports it beside the page). One
// module so they all read the same.
//
// At rig load (prepareFaceRig), once per geometry, nothing per frame:
//  - morph NORMAL deltas for targets that have none (vertex normals of base + delta
//    minus those of the base), so three.js lights the deformed surface;
//  - a per-target crease term written as morph COLOR deltas: the change a target makes
//    to each vertex's local concavity, κ = n·(mean of its 1-ring − p) / mean edge length
//    (the umbrella operator of Taubin 1995, "A signal processing approach to fair surface
//    design", projected on the normal). Where a target folds the skin in (κ grows) the
//    vertex darkens: colour delta = −base colour × occlusion, so three.js's own morph
//    blending (colour += Σ weight × delta) shades folds with the current weights;
//  - a static cavity term baked into the base colour: how far a vertex lies behind its
//    mesh's front envelope (the highest z over its (x, y) cell of a grid seen from the
//    front; two-sided, see cavityDepth), so what its own mesh closes in reads darker, as
//    the CPU renderer's ambient occlusion does (tools/rig/src/render.cpp). Per mesh: where
//    teeth, tongue and eyes are meshes of their own (the default head), the lips and lids
//    do not shade them (their own baked colours darken towards the back);
//  - a skin material: the rig's own base colour, textures and vertex colours, Blinn-Phong
//    with skin's reflectance and a rim term (skinMaterial), both sides drawn, with back
//    faces (the inside of the mouth and lids) dim and unlit, as the CPU renderer shades
//    them (there albedo × 0.1 in display values, here × SHADING.backFace in linear light,
//    which the tone mapping's toe brings to about as dark).
// Lights (addFaceLights): a portrait set-up like the CPU renderer's: the key above the
// camera and to the viewer's left (SHADING.keySide mirrors it), a fill from the right, a
// low fill under the key's side, a sky/ground hemisphere whose ground is a warm bounce
// (under the chin and the nose a soft shadow, as the CPU renderer's, not a dark band).
// With symmetric lights (before 2026-12-21) the nose had no sides; shading.test.mjs checks
// symmetry by drawing a pose with the set-up mirrored and comparing mirror images.
// Tone mapping: Khronos PBR Neutral, sRGB output (configureRenderer).
import * as THREE from 'three';

export const SHADING = {
  creaseMax: 0.75,       // most a fold darkens a vertex at weight 1 (share of its colour)
  creasePercentile: 0.99, // the rig's Δκ at this percentile darkens by creaseMax·0.9
  cavityMax: 0.3,        // most the cavity term darkens (deepest interior)
  cavityDepth: 0.08,     // depth below the front envelope (share of the face's width) at full cavity
  backFace: 0.03,        // back faces: albedo × this in linear light, unlit; after the tone
                         // mapping's toe about as dark as the CPU renderer's 0.1 × (display values)
                         // (0.6, then 0.25 until 2026-12-22, a third to a half of albedo on screen:
                         // on ICT-FaceKit the lids' insides above the drawn eyeballs read as grey arcs)
  specular: 0.028,       // skin's reflectance at normal incidence (skinMaterial)
  shininess: 28,         // Blinn exponent, as the CPU renderer's key highlight
  rim: 0.05,             // (1 − n·v)³ × this added in linear light (the CPU renderer adds × 0.10 to display values)
  vertexColoursSRGB: true, // vertex colours are display values, as the CPU renderer shows them
  morphSlots: true,       // false: three.js's own morph loops always (the same picture, slower)
  keySide: 1,             // the key light from the viewer's left (1) or right (−1): addFaceLights
};

// IEC 61966-2-1 (sRGB) decoding
const srgbToLinear = (c) => (c < 0.04045 ? c * 0.0773993808 : Math.pow(c * 0.9478672986 + 0.0521327014, 2.4));

function meshesOf(root) {
  const out = [];
  root.traverse((o) => { if (o.isMesh && o.geometry && o.geometry.getAttribute('position')) out.push(o); });
  return out;
}

// Area-weighted vertex normals of positions `p` (Float32Array xyz) over triangles `tri`.
function vertexNormals(p, tri, out) {
  out.fill(0);
  for (let t = 0; t < tri.length; t += 3) {
    const a = 3 * tri[t], b = 3 * tri[t + 1], c = 3 * tri[t + 2];
    const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
    const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
    const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    for (const v of [a, b, c]) { out[v] += nx; out[v + 1] += ny; out[v + 2] += nz; }
  }
  for (let i = 0; i < out.length; i += 3) {
    const l = Math.hypot(out[i], out[i + 1], out[i + 2]) || 1;
    out[i] /= l; out[i + 1] /= l; out[i + 2] /= l;
  }
  return out;
}

// 1-ring neighbours in CSR form {start, list} from the triangles.
function neighbours(n, tri) {
  const deg = new Uint32Array(n + 1);
  for (let t = 0; t < tri.length; t += 3)
    for (let k = 0; k < 3; ++k) { deg[tri[t + k]] += 2; }
  const start = new Uint32Array(n + 1);
  for (let i = 0; i < n; ++i) start[i + 1] = start[i] + deg[i];
  const fill = start.slice(0, n);
  const list = new Uint32Array(start[n]);
  for (let t = 0; t < tri.length; t += 3)
    for (let k = 0; k < 3; ++k) {
      const v = tri[t + k];
      list[fill[v]++] = tri[t + (k + 1) % 3];
      list[fill[v]++] = tri[t + (k + 2) % 3];
    }
  return { start, list };  // an edge shared by two triangles counts twice: an even weight
}

// κ per vertex: normal · (1-ring mean − p) / mean edge length.
function concavity(p, nrm, ring, out) {
  const { start, list } = ring;
  const n = out.length;
  for (let i = 0; i < n; ++i) {
    const s = start[i], e = start[i + 1];
    if (e === s) { out[i] = 0; continue; }
    let mx = 0, my = 0, mz = 0, len = 0;
    const px = p[3 * i], py = p[3 * i + 1], pz = p[3 * i + 2];
    for (let k = s; k < e; ++k) {
      const j = 3 * list[k];
      const dx = p[j] - px, dy = p[j + 1] - py, dz = p[j + 2] - pz;
      mx += dx; my += dy; mz += dz;
      len += Math.hypot(dx, dy, dz);
    }
    const m = e - s;
    out[i] = len > 0 ? (nrm[3 * i] * mx + nrm[3 * i + 1] * my + nrm[3 * i + 2] * mz) / m / (len / m) : 0;
  }
  return out;
}

function smooth(values, ring, passes) {
  const { start, list } = ring;
  let a = values, b = new Float32Array(values.length);
  for (let p = 0; p < passes; ++p) {
    for (let i = 0; i < a.length; ++i) {
      let s = a[i] * 2, w = 2;
      for (let k = start[i]; k < start[i + 1]; ++k) { s += a[list[k]]; w += 1; }
      b[i] = s / w;
    }
    [a, b] = [b, a];
  }
  return a;
}

function triangles(geo, n) {
  if (geo.index) return geo.index.array;
  const t = new Uint32Array(n);
  for (let i = 0; i < n; ++i) t[i] = i;
  return t;
}

// x, y, z of every element of a vertex attribute (position, normal), as a flat array.
function xyzOf(attr) {
  const n = attr.count;
  const out = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) { out[3 * i] = attr.getX(i); out[3 * i + 1] = attr.getY(i); out[3 * i + 2] = attr.getZ(i); }
  return out;
}

// Positions (`normals` false) or normals (true) of `mesh`, flat in its own axes, in world
// space (+z the face's front, +y up): a rig's nodes may turn its mesh (Face Cap's is
// modelled z-up and turned by 90° about x), and the mesh's own axes then say nothing about
// front or up.
function toWorld(mesh, xyz, normals) {
  const m = normals ? new THREE.Matrix3().getNormalMatrix(mesh.matrixWorld) : mesh.matrixWorld;
  const out = new Float32Array(xyz.length);
  const v = new THREE.Vector3();
  for (let i = 0; i < xyz.length; i += 3) {
    v.set(xyz[i], xyz[i + 1], xyz[i + 2]);
    if (normals) v.applyMatrix3(m).normalize(); else v.applyMatrix4(m);
    out[i] = v.x; out[i + 1] = v.y; out[i + 2] = v.z;
  }
  return out;
}

// What the face box and the shading read of a mesh at rest, computed once per mesh:
// positions `p` (own axes), triangles `tri`, normals from the triangles `nb`, and the
// positions and those normals in world space (`pw`, `nw`).
function restOf(mesh) {
  mesh.updateWorldMatrix(true, false);
  const pos = mesh.geometry.getAttribute('position');
  const p = xyzOf(pos);
  const tri = triangles(mesh.geometry, pos.count);
  const nb = vertexNormals(p, tri, new Float32Array(3 * pos.count));
  return { p, tri, nb, pw: toWorld(mesh, p, false), nw: toWorld(mesh, nb, true) };
}

// The face's box (brows to chin): the rest positions of the front-facing vertices the
// expression targets move, each target's over its full width at half maximum (the
// vertices it moves by at least half its largest displacement: where the action shows;
// ICT-FaceKit's brow raise drags the scalp to the crown at 0.3 of its peak, and with
// that tail in the box its faces were drawn head and shoulders, ~100 px wide at 1440 px).
// Targets that move most of the mesh (head turns: > 40 % of
// the vertices) are left out; targets that drag a large part along (a jaw drop: > 20 %,
// neck included) do not widen the box but lower its bottom by how far they drop the chin.
// Null without targets.
function expressionBox(mesh, rest) {
  const geo = mesh.geometry;
  const pos = geo.getAttribute('position');
  const nrm = geo.getAttribute('normal');
  const morphs = geo.morphAttributes.position || [];
  if (!morphs.length) return null;
  const n = pos.count;
  const rel = geo.morphTargetsRelative;
  // in world space (restOf); the rig's own normals where it has them, else those from its
  // triangles (ICT-FaceKit has none: without them every vertex counted as facing the front;
  // on ICT the box came out the same, its targets moving little behind the face, but a rig
  // whose targets move the back of the head would have had it in the box)
  const { pw: wp } = rest;
  const nw = nrm ? toWorld(mesh, xyzOf(nrm), true) : rest.nw;
  const front = new Uint8Array(n);
  for (let i = 0; i < n; ++i) front[i] = nw[3 * i + 2] >= 0.35 ? 1 : 0;
  const L = new THREE.Matrix3().setFromMatrix4(mesh.matrixWorld).elements;  // column-major
  const v = new THREE.Vector3();
  // a target's displacement of vertex i in world space, into dw[0..2]
  const dw = [0, 0, 0];
  const delta = (m, i) => {
    const dx = m.getX(i) - (rel ? 0 : pos.getX(i)), dy = m.getY(i) - (rel ? 0 : pos.getY(i)), dz = m.getZ(i) - (rel ? 0 : pos.getZ(i));
    for (let c = 0; c < 3; ++c) dw[c] = L[c] * dx + L[c + 3] * dy + L[c + 6] * dz;
    return dw;
  };
  const moved = new Uint8Array(n);
  const wide = [];
  const d = new Float32Array(n);
  for (const m of morphs) {
    let big = 0, max = 0;
    for (let i = 0; i < n; ++i) {
      const [x, y, z] = delta(m, i);
      d[i] = Math.hypot(x, y, z);
      if (d[i] > max) max = d[i];
    }
    if (max <= 0) continue;
    for (let i = 0; i < n; ++i) if (d[i] > 0.05 * max) big++;
    if (big > 0.4 * n) continue;
    if (big > 0.2 * n) { wide.push(m); continue; }
    for (let i = 0; i < n; ++i) if (d[i] >= 0.5 * max && front[i]) moved[i] = 1;
  }
  const box = new THREE.Box3();
  for (let i = 0; i < n; ++i) if (moved[i]) box.expandByPoint(v.set(wp[3 * i], wp[3 * i + 1], wp[3 * i + 2]));
  if (box.isEmpty()) return null;
  // how far the wide targets lower the chin: the largest drop of a front vertex near the
  // box's bottom (within a tenth of its height), at most 15 % of the height
  const h = box.max.y - box.min.y;
  let drop = 0;
  for (const m of wide)
    for (let i = 0; i < n; ++i) {
      if (!front[i] || Math.abs(wp[3 * i + 1] - box.min.y) > 0.1 * h || wp[3 * i] < box.min.x || wp[3 * i] > box.max.x) continue;
      drop = Math.max(drop, -delta(m, i)[1]);
    }
  const chin = box.min.y;
  box.min.y -= Math.min(0.15 * h, drop);
  box.userData = { chinY: chin };
  return box;
}

// Depth of each vertex behind the front envelope, in world units (`p`, `nrm` and `box` in
// world space, +z the face's front), over the part of the mesh inside `box` (x, y); 0
// elsewhere. The envelope is
// two-sided: a vertex is as deep as the lower of the surfaces in front of it above and
// below (the highest z over the cells within `reach` above its cell, and within `reach`
// below it), so a cavity is what the mesh closes in on both sides (teeth behind the lips
// where they are one mesh with them) and an overhang is not one (the nose's underside lies
// behind the tip, but the lip below it is open to the light; a one-sided envelope
// darkened it into a brown band across the face).
function cavityDepth(p, nrm, box, grid = 96, reach = 3) {
  const n = p.length / 3;
  const out = new Float32Array(n);
  if (!box) return out;
  const x0 = box.min.x, y0 = box.min.y;
  const sx = (box.max.x - x0) / grid || 1, sy = (box.max.y - y0) / grid || 1;
  const top = new Float32Array(grid * grid).fill(-Infinity);
  const cellOf = (i) => {
    const gx = Math.floor((p[3 * i] - x0) / sx), gy = Math.floor((p[3 * i + 1] - y0) / sy);
    return gx < 0 || gy < 0 || gx >= grid || gy >= grid ? -1 : gy * grid + gx;
  };
  for (let i = 0; i < n; ++i) {
    const c = cellOf(i);
    if (c >= 0 && p[3 * i + 2] > top[c]) top[c] = p[3 * i + 2];
  }
  // the envelope above a cell (the `reach` rows over it) and below it (the `reach` rows
  // under it), one column either side (cells a vertex missed)
  const span = (gx, gy, dy0, dy1) => {
    let m = -Infinity;
    for (let dy = dy0; dy <= dy1; ++dy)
      for (let dx = -1; dx <= 1; ++dx) {
        const x = gx + dx, y = gy + dy;
        if (x >= 0 && y >= 0 && x < grid && y < grid && top[y * grid + x] > m) m = top[y * grid + x];
      }
    return m;
  };
  const env = new Float32Array(grid * grid);
  for (let gy = 0; gy < grid; ++gy)
    for (let gx = 0; gx < grid; ++gx) env[gy * grid + gx] = Math.min(span(gx, gy, 1, reach), span(gx, gy, -reach, -1));
  for (let i = 0; i < n; ++i) {
    const c = cellOf(i);
    if (c < 0 || nrm[3 * i + 2] < -0.3) continue;  // the back of the head is never seen
    out[i] = Math.max(0, env[c] - p[3 * i + 2]);
  }
  return out;
}

// Skin material from the rig's own: keeps colour, maps and vertex colours; back faces dark.
function skinMaterial(old, vertexColors) {
  // Blinn-Phong: the diffuse shading skin reads by under soft light, and a highlight of
  // the key, as the CPU renderer's (exponent 28; tools/rig/src/render.cpp). Skin's
  // reflectance at normal incidence is about 0.028 (its index of refraction, ~1.4; Weyrich
  // et al. 2006, "Analysis of human faces using a measurement-based skin reflectance
  // model"), rising by Fresnel (Schlick) towards grazing. Under a software rasteriser
  // (SwiftShader) it costs about a tenth to a fifth more a draw than diffuse alone
  // (docs/BENCHMARKS.md, "The Phong skin's cost")
  const m = new THREE.MeshPhongMaterial({
    specular: new THREE.Color(SHADING.specular, SHADING.specular, SHADING.specular),
    shininess: SHADING.shininess,
    color: old && old.color ? old.color.clone() : new THREE.Color(1, 1, 1),
    map: old ? old.map || null : null,
    normalMap: old ? old.normalMap || null : null,
    vertexColors, side: THREE.DoubleSide,
    transparent: !!(old && old.transparent), opacity: old && old.opacity !== undefined ? old.opacity : 1,
    alphaTest: old ? old.alphaTest || 0 : 0,
  });
  if (old && old.name) m.name = old.name;
  m.userData.mienSkin = true;
  return shadeSkin(m);
}

// Gives every mesh under `root` (a clone of a prepared rig: clones share materials) its
// own skin materials, so one view's morph slots (below) never switch another view's
// program. Call once per clone.
export function ownSkins(root) {
  const own = (m) => (m && m.userData && m.userData.mienSkin ? shadeSkin(m.clone()) : m);
  root.traverse((o) => {
    if (o.isMesh) o.material = Array.isArray(o.material) ? o.material.map(own) : own(o.material);
  });
}

// Releases what ownSkins made (the geometry and textures stay: they are the rig's).
export function disposeOwnSkins(root) {
  root.traverse((o) => {
    if (o.isMesh) (Array.isArray(o.material) ? o.material : [o.material]).forEach((m) => m && m.userData && m.userData.mienSkin && m.dispose());
  });
}

// Morph targets through a few slots. three.js's vertex shader visits every morph target
// of every vertex in three loops (position, normal, colour), skipping weight 0 with a
// branch; a software rasteriser (SwiftShader: tests, machines without a GPU) pays for
// every visit: with the default head's 39 targets that was three quarters of a face's
// drawing time (docs/studio.md, "Drawing cost"). A pose moves a mesh with few targets at
// once (4–7 in a generation's animations), so the shader reads only the non-zero ones of
// those that move the mesh, listed per draw as (index, weight) slots; 0, 4 or 8 slots,
// by the pose; a pose with more draws with three.js's own loops. The programs are
// compiled once and cached.
export const MORPH_SLOTS = [0, 4, 8];
const SLOTS_MAX = MORPH_SLOTS[MORPH_SLOTS.length - 1];
const slotLoop = (what, offset, expr) => `
  for ( int k = 0; k < MIEN_MORPH_SLOTS; k ++ ) {
    int texel = gl_VertexID * MORPHTARGETS_TEXTURE_STRIDE + ${offset};
    int y = texel / morphTargetsTextureSize.x;
    ${what} += ${expr}( texelFetch( morphTargetsTexture, ivec3( texel - y * morphTargetsTextureSize.x, y, mienMorphIndex[ k ] ), 0 ) ) * mienMorphWeight[ k ];
  }`;

// The shading hooks of a skin material (back faces; morph slots). Returns m.
function shadeSkin(m) {
  const index = { value: new Int32Array(SLOTS_MAX) };
  const weight = { value: new Float32Array(SLOTS_MAX) };
  m.defines = { ...(m.defines || {}) };
  m.onBeforeCompile = (shader) => {
    shader.uniforms.backFace = { value: SHADING.backFace };
    shader.uniforms.rim = { value: SHADING.rim };
    shader.fragmentShader = shader.fragmentShader
      .replace('void main() {', 'uniform float backFace;\nuniform float rim;\nvoid main() {')
      // no highlight on hair-dark albedo (the brows and hairline are painted skin here, with
      // no gloss map: a skin highlight on them turned them grey); skin and lips keep theirs
      .replace('#include <lights_fragment_end>', '#include <lights_fragment_end>\n\treflectedLight.directSpecular *= smoothstep( 0.015, 0.06, dot( diffuseColor.rgb, vec3( 0.2126, 0.7152, 0.0722 ) ) );')
      // a rim where the surface turns away from the viewer, as the CPU renderer's: the
      // cheek's and jaw's outline reads against the background
      .replace('#include <opaque_fragment>', '\toutgoingLight += rim * pow( 1.0 - saturate( dot( normal, normalize( vViewPosition ) ) ), 3.0 );\n#include <opaque_fragment>')
      // back faces (the inside of the mouth and lids): albedo × backFace, unlit, as the
      // CPU renderer draws them, so the mouth reads as a dim cavity, not a black hole
      .replace('#include <opaque_fragment>', '\tif ( ! gl_FrontFacing ) outgoingLight = diffuseColor.rgb * backFace;\n#include <opaque_fragment>');
    // The slots' uniforms go into every program's uniforms, those of three.js's own
    // loops too: three.js keeps a material's uniform list from the program it compiled
    // last, and a material that went to the loops (a pose with more than SLOTS_MAX
    // targets) and back to a slot program it had compiled before would otherwise never
    // upload its slots again, and draw with what another view last uploaded into the
    // shared program (another face's pose: shading.test.mjs redraws after such a switch).
    shader.uniforms.mienMorphIndex = index;
    shader.uniforms.mienMorphWeight = weight;
    // The folds' darkening adds up over the targets of a pose (each relative colour
    // target takes up to creaseMax of the base colour): the several targets of
    // ICT-FaceKit's anger eights went past the whole colour, to negative albedo, drawn as
    // blue-black streaks down the nasolabial folds (folds.test.mjs). A vertex keeps at
    // least (1 - creaseMax) of its base colour.
    shader.vertexShader = shader.vertexShader.replace('#include <batching_vertex>', `#if defined( USE_MORPHCOLORS ) && defined( USE_COLOR )
  vColor.rgb = max( vColor.rgb, color.rgb * ${(1 - SHADING.creaseMax).toFixed(4)} );
#endif
#include <batching_vertex>`);
    if (!('MIEN_MORPH_SLOTS' in m.defines)) return;  // three.js's own loops
    shader.vertexShader = shader.vertexShader
      .replace('#include <morphtarget_pars_vertex>', `#include <morphtarget_pars_vertex>
#ifdef USE_MORPHTARGETS
  uniform int mienMorphIndex[ ${SLOTS_MAX} ];
  uniform float mienMorphWeight[ ${SLOTS_MAX} ];
#endif`)
      .replace('#include <morphtarget_vertex>', `#ifdef USE_MORPHTARGETS
  transformed *= morphTargetBaseInfluence;${slotLoop('transformed', 0, 'vec3')}
#endif`)
      .replace('#include <morphnormal_vertex>', `#ifdef USE_MORPHNORMALS
  objectNormal *= morphTargetBaseInfluence;${slotLoop('objectNormal', 1, 'vec3')}
#endif`)
      .replace('#include <morphcolor_vertex>', `#if defined( USE_MORPHCOLORS ) && defined( USE_COLOR_ALPHA )
  vColor *= morphTargetBaseInfluence;${slotLoop('vColor', 2, 'vec4')}
#elif defined( USE_MORPHCOLORS ) && defined( USE_COLOR )
  vColor.rgb *= morphTargetBaseInfluence;${slotLoop('vColor.rgb', 2, 'vec3')}
#endif`);
  };
  m.customProgramCacheKey = () => `mien-skin-${m.defines.MIEN_MORPH_SLOTS ?? 'all'}`;
  // Per draw, after the caller set the object's influences and before three.js uploads
  // this material's uniforms (every draw does: each mesh of a view has its own material).
  m.onBeforeRender = (renderer, scene, camera, geometry, object) => {
    const inf = object.morphTargetInfluences;
    if (!inf) return;
    const moves = geometry.userData.mienMoves;
    let k = 0;
    for (let i = 0; i < inf.length; i++) {
      if (inf[i] === 0 || (moves && !moves[i])) continue;
      if (k < SLOTS_MAX) { index.value[k] = i; weight.value[k] = inf[i]; }
      k++;
    }
    for (let j = k; j < SLOTS_MAX; j++) { index.value[j] = 0; weight.value[j] = 0; }
    const slots = SHADING.morphSlots ? MORPH_SLOTS.find((n) => k <= n) : undefined;
    if (slots !== m.defines.MIEN_MORPH_SLOTS) {
      if (slots === undefined) delete m.defines.MIEN_MORPH_SLOTS; else m.defines.MIEN_MORPH_SLOTS = slots;
      m.needsUpdate = true;
    }
  };
  return m;
}

// Prepares a loaded glTF scene for the studio's views (see the top of the file).
// Returns {faceBox}: the world box of the face (what the expression targets move), or
// null when the rig has no targets.
export function prepareFaceRig(scene) {
  scene.updateMatrixWorld(true);
  const meshes = meshesOf(scene);
  const rests = new Map(meshes.map((mesh) => [mesh, restOf(mesh)]));
  let faceBox = null;
  for (const mesh of meshes) {
    const b = expressionBox(mesh, rests.get(mesh));
    if (b) faceBox = faceBox ? Object.assign(faceBox.union(b), { userData: { chinY: Math.min(faceBox.userData.chinY, b.userData.chinY) } }) : b;
  }
  // a geometry shared by several meshes is prepared once, by the first of them: its cavity
  // is that mesh's (in world space), whatever the others' transforms
  const done = new Set();
  for (const mesh of meshes) {
    const geo = mesh.geometry;
    if (done.has(geo)) continue;
    done.add(geo);
    const pos = geo.getAttribute('position');
    const n = pos.count;
    const { p, tri, nb, pw, nw } = rests.get(mesh);
    const ring = neighbours(n, tri);
    const morphs = geo.morphAttributes.position || [];
    const rel = geo.morphTargetsRelative;
    // base colour (RGB) of each vertex: the rig's vertex colours, else white (times the
    // material's colour and texture in the shader)
    const col = geo.getAttribute('color');
    const itemSize = col ? col.itemSize : 3;
    const base = new Float32Array(n * itemSize);
    // The CPU renderer shows vertex colours as display (sRGB) values; read so here too,
    // or the page's sRGB output would pale them.
    const lin = (c) => (SHADING.vertexColoursSRGB ? srgbToLinear(c) : c);
    for (let i = 0; i < n; ++i) {
      base[itemSize * i] = col ? lin(col.getX(i)) : 1;
      base[itemSize * i + 1] = col ? lin(col.getY(i)) : 1;
      base[itemSize * i + 2] = col ? lin(col.getZ(i)) : 1;
      if (itemSize === 4) base[itemSize * i + 3] = col ? col.getW(i) : 1;
    }
    // static cavity, in world space (+z the face's front: a rig's nodes may turn its mesh)
    // over the face from the brows to the chin at rest (under the chin, the neck lies
    // behind the chin's envelope too, but a darker neck reads as dirt)
    const cavityBox = faceBox ? new THREE.Box3(new THREE.Vector3(faceBox.min.x, faceBox.userData.chinY, faceBox.min.z), faceBox.max.clone()) : null;
    const depth = cavityDepth(pw, nw, cavityBox);
    const width = cavityBox ? cavityBox.max.x - cavityBox.min.x : 0;
    if (width > 0) {
      const d = smooth(depth, ring, 2);
      for (let i = 0; i < n; ++i) {
        const t = Math.min(1, d[i] / (SHADING.cavityDepth * width));
        const k = 1 - SHADING.cavityMax * t * t * (3 - 2 * t);
        for (let c = 0; c < 3; ++c) base[itemSize * i + c] *= k;
      }
    }
    // per-target normals and creases
    const needNormals = morphs.length && !geo.morphAttributes.normal;
    const normalDeltas = [];
    const creases = [];
    const kb = concavity(p, nb, ring, new Float32Array(n));
    const q = new Float32Array(n * 3), nt = new Float32Array(n * 3), kt = new Float32Array(n);
    const positives = [];
    for (const m of morphs) {
      for (let i = 0; i < n; ++i) {
        q[3 * i] = m.getX(i) + (rel ? p[3 * i] : 0);
        q[3 * i + 1] = m.getY(i) + (rel ? p[3 * i + 1] : 0);
        q[3 * i + 2] = m.getZ(i) + (rel ? p[3 * i + 2] : 0);
      }
      vertexNormals(q, tri, nt);
      if (needNormals) {
        const dn = new Float32Array(n * 3);
        for (let i = 0; i < 3 * n; ++i) dn[i] = rel ? nt[i] - nb[i] : nt[i];
        normalDeltas.push(new THREE.BufferAttribute(dn, 3));
      }
      concavity(q, nt, ring, kt);
      const dk = new Float32Array(n);
      for (let i = 0; i < n; ++i) {
        dk[i] = Math.max(0, kt[i] - kb[i]);
        if (dk[i] > 0) positives.push(dk[i]);
      }
      creases.push(smooth(dk, ring, 2));
    }
    if (needNormals) geo.morphAttributes.normal = normalDeltas;
    if (morphs.length) {
      positives.sort((a, b) => a - b);
      const ref = positives.length ? positives[Math.floor(SHADING.creasePercentile * (positives.length - 1))] : 0;
      const gain = ref > 0 ? (0.9 * SHADING.creaseMax) / ref : 0;
      geo.morphAttributes.color = creases.map((dk) => {
        const dc = new Float32Array(n * itemSize);
        for (let i = 0; i < n; ++i) {
          const o = Math.min(SHADING.creaseMax, gain * dk[i]);
          for (let c = 0; c < 3; ++c) dc[itemSize * i + c] = rel ? -base[itemSize * i + c] * o : base[itemSize * i + c] * (1 - o);
        }
        return new THREE.BufferAttribute(dc, itemSize);
      });
    }
    geo.setAttribute('color', new THREE.BufferAttribute(base, itemSize));
    // which targets move this geometry at all (relative targets: the morph slots skip the
    // others; absolute ones always count)
    if (rel && morphs.length) {
      geo.userData.mienMoves = Uint8Array.from(morphs, (_, t) => ['position', 'normal', 'color']
        .some((k) => geo.morphAttributes[k] && geo.morphAttributes[k][t] && geo.morphAttributes[k][t].array.some((v) => v !== 0)));
    }
  }
  for (const mesh of meshes) {
    const mats = Array.isArray(mesh.material) ? mesh.material : [mesh.material];
    const skin = mats.map((m) => skinMaterial(m, true));
    mesh.material = Array.isArray(mesh.material) ? skin : skin[0];
    mats.forEach((m) => m && m.dispose && m.dispose());
  }
  return { faceBox };
}

// The studio's lights, placed around `focus` at `dist` in front (+z) of it.
export function addFaceLights(scene) {
  const group = new THREE.Group();
  group.name = 'face-lights';
  const mk = (i) => {
    const l = new THREE.DirectionalLight(0xffffff, i);
    group.add(l);
    group.add(l.target);
    return l;
  };
  const lights = {
    // a portrait set-up, as the CPU renderer's: the key above and to one side of the
    // camera (SHADING.keySide), so that the nose, the cheekbones and the brow ridge
    // show their form; a fill from the other side at the eyes' height; a low fill under
    // the key's side; and a sky/ground hemisphere whose ground is a warm bounce, as from
    // a light floor or a reflector card, so the surfaces that face down (under the
    // chin, the nose, the lids) read as soft shadow, not as dark bands
    key: mk(3.3),
    fill: mk(0.55),
    low: mk(0.55),
    sky: new THREE.HemisphereLight(0xdfe6f0, 0xe0c8b4, 0.65),
  };
  lights.key.color.set(0xfff4ea);
  group.add(lights.sky);
  scene.add(group);
  return {
    group,
    // directions from the focus in the camera's frame (camera on +z, +x to the viewer's
    // right); SHADING.keySide −1 mirrors the set-up (the symmetry test draws both)
    place(focus, dist) {
      const s = SHADING.keySide < 0 ? -1 : 1;
      const put = (l, x, y, z) => { l.position.set(focus.x + s * x * dist, focus.y + y * dist, focus.z + z * dist); l.target.position.copy(focus); };
      put(lights.key, -0.45, 0.6, 1);
      put(lights.fill, 0.8, 0.05, 0.7);
      put(lights.low, -0.9, -0.6, 0.6);
    },
  };
}

export function configureRenderer(renderer) {
  renderer.toneMapping = THREE.NeutralToneMapping;
  renderer.toneMappingExposure = 1.0;
  renderer.outputColorSpace = THREE.SRGBColorSpace;
}
