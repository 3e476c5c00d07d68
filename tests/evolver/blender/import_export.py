# import_export.py — Blender's own glTF importer (File > Import > glTF 2.0) on what
# `mien-evolver export gltf` wrote, run by export_gltf_test.cpp:
#
#   blender -b --factory-startup --python-exit-code 1 -P import_export.py -- DIR
#
# DIR holds expected.json (the runtime's weights at chosen times, written by the test) and
# the .glb files it names. For each file: the mesh with the targets comes in as an object
# whose shape keys are the targets, by name and in order; every animation becomes a
# shape-key action of LINEAR keys named "<animation>_<object>"; each action, evaluated at
# the checked times, gives the runtime's weights (on a baked frame; between two, their
# chord). For the export onto a user's rig (Face Cap): its meshes and its own animations
# come in too. Any mismatch raises, so Blender exits 1; the last line reports what was
# checked.
import json
import os
import sys

import bpy
import numpy

# Debian 12's Blender 3.4.1 glTF importer calls numpy.bool, which numpy 1.24 removed; the
# importer was fixed in Blender 3.5 and not backported (KhronosGroup/glTF-Blender-IO#1844).
# The alias was the builtin bool, so restoring it changes nothing else.
if not hasattr(numpy, 'bool'):
    numpy.bool = bool

DIR = sys.argv[sys.argv.index('--') + 1]
expected = json.load(open(os.path.join(DIR, 'expected.json')))


def check(ok, what):
    if not ok:
        raise AssertionError(what)


def import_one(spec):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    # the importer puts a key at time × the scene's frame rate: the bank's, so that every
    # baked frame lands on a whole Blender frame
    fps = expected['fps']
    bpy.context.scene.render.fps = round(fps)
    bpy.context.scene.render.fps_base = round(fps) / fps
    bpy.ops.import_scene.gltf(filepath=os.path.join(DIR, spec['glb']))
    targets = spec['targets']
    morph = [o for o in bpy.data.objects if o.type == 'MESH' and o.data.shape_keys]
    check(len(morph) == 1, f"{spec['glb']}: one mesh object with shape keys, got {[o.name for o in morph]}")
    obj = morph[0]
    keys = [k.name for k in obj.data.shape_keys.key_blocks]
    check(keys[1:] == targets, f"{spec['glb']}: shape keys {keys[1:8]}... are the targets {targets[:7]}...")
    actions = {a.name: a for a in bpy.data.actions}
    check(len(actions) == spec['animations'], f"{spec['glb']}: {len(actions)} actions, want {spec['animations']}")
    for own in spec.get('own_animations', []):
        check(any(own in name for name in actions), f"{spec['glb']}: the rig's own animation {own!r} kept ({list(actions)[:6]})")
    if 'meshes' in spec:
        meshes = {o.data.name for o in bpy.data.objects if o.type == 'MESH'}
        check(len(meshes) == spec['meshes'], f"{spec['glb']}: {len(meshes)} meshes, want {spec['meshes']}")
    checked = 0
    for c in spec['checks']:
        # on a baked frame the runtime's weight; between two, Blender's LINEAR keys give
        # the chord of the two frames' weights (`lerp`; on a frame the same value)
        frame = c['time'] * fps
        name = f"{c['animation']}_{obj.name}"
        check(name in actions, f"{spec['glb']}: an action {name!r} ({list(actions)[:4]})")
        action = actions[name]
        for k, target in enumerate(targets):
            fc = action.fcurves.find(f'key_blocks["{target}"].value')
            check(fc is not None, f"{name}: a curve for {target}")
            check(all(p.interpolation == 'LINEAR' for p in fc.keyframe_points), f"{name}: {target}'s keys are LINEAR")
            got = fc.evaluate(frame)
            check(abs(got - c['lerp'][k]) <= c['tolerance_lerp'],
                  f"{name} at {c['time']:.4f} s (frame {frame:.2f}): {target} {got:.6f}, "
                  f"the runtime's frames give {c['lerp'][k]:.6f} (the runtime itself {c['runtime'][k]:.6f})")
            checked += 1
    check(checked == len(spec['checks']) * len(targets), f"{spec['glb']}: {checked} weights checked")
    duration = {n: d for n, d in spec['durations'].items()}
    for n, d in duration.items():
        a = actions[f"{n}_{obj.name}"]
        check(abs(a.frame_range[1] / fps - d) < 1e-3, f"{n}: lasts {a.frame_range[1] / fps:.4f} s, the runtime's cycle {d:.4f} s")
    return len(actions), checked


total_actions, total_checked = 0, 0
for spec in [expected] + ([expected['rig']] if 'rig' in expected else []):
    a, c = import_one(spec)
    total_actions += a
    total_checked += c
    print(f"blender: {spec['glb']}: {a} actions, {c} weights as the runtime shows them")
print(f"blender {bpy.app.version_string}: {total_actions} actions, {total_checked} weights checked")
