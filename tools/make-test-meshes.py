#!/usr/bin/env python3
"""Write the generated test meshes of meshes/generated/ (plain python3, no packages).

Usage: tools/make-test-meshes.py [OUTDIR]   (default: meshes/generated next to this script)

Every file is a deterministic function of this script: running it again gives the same
bytes.  meshes/generated/PROVENANCE.md lists what each file is; the tests rely on the
numbers given there (areas, volumes, facet counts), which follow from the geometry below.

Winding: counter-clockwise seen from outside, so the right-hand normal points outwards.
Solar arrays are thin closed boxes (1.0 m x 2.0 m x 0.02 m), i.e. double-sided plates
with a thickness, so every shell is closed and manifold.  The plate-shadow case uses
single-sided plates (two triangles each, normal +z).
"""
import base64
import json
import math
import os
import struct
import sys


# --- geometry ---------------------------------------------------------------

def box(lo, hi, materials, group):
    """12 triangles of an axis-aligned box, outward winding.

    materials: dict face name ('-x', '+x', '-y', '+y', '-z', '+z') -> material.
    Faces are listed in that order, two triangles each.  Returns (vertices, triangles)
    with triangles as (i, j, k, material, group) on the local vertex list.
    """
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    # quads counter-clockwise seen from outside
    quads = {
        '-x': (0, 4, 7, 3), '+x': (1, 2, 6, 5),
        '-y': (0, 1, 5, 4), '+y': (3, 7, 6, 2),
        '-z': (0, 3, 2, 1), '+z': (4, 5, 6, 7),
    }
    tris = []
    for face in ('-x', '+x', '-y', '+y', '-z', '+z'):
        if face not in materials:
            continue
        a, b, c, d = quads[face]
        m = materials[face]
        tris.append((a, b, c, m, group))
        tris.append((a, c, d, m, group))
    return v, tris


class Model:
    def __init__(self):
        self.v = []      # (x, y, z)
        self.t = []      # (i, j, k, material, group), 0-based

    def add(self, part):
        verts, tris = part
        base = len(self.v)
        self.v.extend(verts)
        self.t.extend((i + base, j + base, k + base, m, g) for i, j, k, m, g in tris)
        return self

    def materials(self):
        out = []
        for t in self.t:
            if t[3] not in out:
                out.append(t[3])
        return out


BUS = ((-0.5, -0.5, -0.75), (0.5, 0.5, 0.75))
BUS_MAT = {'-x': 'bus_mli', '+x': 'bus_mli', '-y': 'bus_mli', '+y': 'bus_mli',
           '-z': 'bus_mli', '+z': 'radiator'}
ARRAY_MAT = {'-x': 'array_back', '+x': 'array_back', '-y': 'array_back', '+y': 'array_back',
             '-z': 'array_back', '+z': 'solar_cell'}
ARRAY_PY = ((-0.5, 0.6, -0.01), (0.5, 2.6, 0.01))
ARRAY_MY = ((-0.5, -2.6, -0.01), (0.5, -0.6, 0.01))


def sat():
    """Box bus (1 x 1 x 1.5 m) with two solar arrays along +y and -y, 0.1 m gap."""
    m = Model()
    m.add(box(*BUS, BUS_MAT, 'bus'))
    m.add(box(*ARRAY_PY, ARRAY_MAT, 'array_py'))
    m.add(box(*ARRAY_MY, ARRAY_MAT, 'array_my'))
    return m


def sat_flipped():
    """sat with the bus +x face (triangles 2 and 3) wound inwards (HPS Fig. 4 case)."""
    m = sat()
    for k in (2, 3):
        i, j, kk, mat, g = m.t[k]
        m.t[k] = (i, kk, j, mat, g)
    return m


def plate_shadow():
    """Square plate of side b = 1 m at z = 0.5 above a square plate of side a = 2 m at
    z = 0, centred, both single-sided with normal +z.  Lit from +z the lower plate's
    lit fraction is 1 - b^2/a^2 = 0.75."""
    m = Model()
    for half, z, mat, g in ((1.0, 0.0, 'plate_lower', 'lower'), (0.5, 0.5, 'plate_upper', 'upper')):
        v = [(-half, -half, z), (half, -half, z), (half, half, z), (-half, half, z)]
        m.add((v, [(0, 1, 2, mat, g), (0, 2, 3, mat, g)]))
    return m


def box_open():
    """Unit cube [0,1]^3 without its +z face: 10 triangles, 4 boundary edges."""
    mats = {f: 'bus_mli' for f in ('-x', '+x', '-y', '+y', '-z')}
    return Model().add(box((0, 0, 0), (1, 1, 1), mats, 'open_box'))


def cube():
    mats = {f: 'bus_mli' for f in ('-x', '+x', '-y', '+y', '-z', '+z')}
    return Model().add(box((0, 0, 0), (1, 1, 1), mats, 'cube'))


# --- writers ----------------------------------------------------------------

def fmt(x):
    return repr(float(x))


def write(path, text_or_bytes):
    mode = 'wb' if isinstance(text_or_bytes, bytes) else 'w'
    with open(path, mode) as f:
        f.write(text_or_bytes)


def obj_text(m, mtl_name, header, extra_lines=()):
    out = ['# ' + line for line in header]
    out.append('mtllib ' + mtl_name)
    for x, y, z in m.v:
        out.append('v %s %s %s' % (fmt(x), fmt(y), fmt(z)))
    group = mat = None
    for i, j, k, tm, tg in m.t:
        if tg != group:
            out.append('g ' + tg)
            group = tg
            mat = None
        if tm != mat:
            out.append('usemtl ' + tm)
            mat = tm
        out.append('f %d %d %d' % (i + 1, j + 1, k + 1))
    out.extend(extra_lines)
    return '\n'.join(out) + '\n'


COLOURS = {
    'bus_mli': (0.85, 0.65, 0.15), 'radiator': (0.9, 0.9, 0.9),
    'solar_cell': (0.05, 0.1, 0.4), 'array_back': (0.6, 0.6, 0.6),
    'plate_upper': (0.8, 0.8, 0.8), 'plate_lower': (0.5, 0.5, 0.5),
}


def mtl_text(names):
    out = ['# rendering colours only; physical properties are in *.materials.ini']
    for n in names:
        r, g, b = COLOURS.get(n, (0.7, 0.7, 0.7))
        out += ['newmtl ' + n, 'Kd %.3f %.3f %.3f' % (r, g, b), '']
    return '\n'.join(out)


def normal(m, t):
    a, b, c = (m.v[t[0]], m.v[t[1]], m.v[t[2]])
    u = [b[i] - a[i] for i in range(3)]
    w = [c[i] - a[i] for i in range(3)]
    n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
    ln = math.sqrt(sum(x * x for x in n)) or 1.0
    return [x / ln for x in n]


def stl_ascii(m, name):
    out = ['solid ' + name]
    for t in m.t:
        n = normal(m, t)
        out.append('  facet normal %s %s %s' % tuple(fmt(x) for x in n))
        out.append('    outer loop')
        for i in t[:3]:
            out.append('      vertex %s %s %s' % tuple(fmt(x) for x in m.v[i]))
        out.append('    endloop')
        out.append('  endfacet')
    out.append('endsolid ' + name)
    return '\n'.join(out) + '\n'


def stl_binary(m, name):
    header = ('binary STL ' + name + ' by tools/make-test-meshes.py').encode().ljust(80, b' ')
    data = [header, struct.pack('<I', len(m.t))]
    for t in m.t:
        vals = normal(m, t) + [c for i in t[:3] for c in m.v[i]]
        data.append(struct.pack('<12fH', *vals, 0))
    return b''.join(data)


def ply_ascii(m, header):
    out = ['ply', 'format ascii 1.0'] + ['comment ' + h for h in header]
    out += ['element vertex %d' % len(m.v), 'property float x', 'property float y',
            'property float z', 'element face %d' % len(m.t),
            'property list uchar int vertex_indices', 'end_header']
    for x, y, z in m.v:
        out.append('%s %s %s' % (fmt(x), fmt(y), fmt(z)))
    for t in m.t:
        out.append('3 %d %d %d' % t[:3])
    return '\n'.join(out) + '\n'


def runs(tris, key):
    """Consecutive runs of triangles with equal key(t), in order."""
    out = []
    for t in tris:
        if out and key(out[-1][0]) == key(t):
            out[-1].append(t)
        else:
            out.append([t])
    return out


def gltf(m, translate_groups, mirror_groups=()):
    """glTF 2.0, one node per group, one primitive per material run, embedded buffer.

    Groups in translate_groups are stored in local coordinates with the node's
    translation taking them back to the body frame (tests the node-transform walk).
    Groups in mirror_groups are stored mirrored (y -> -y) with a node scale (1, -1, 1);
    their local triangles are wound counter-clockwise in local coordinates, so, as the
    glTF specification says for a negative-determinant transform, they appear clockwise
    in the body frame and the loader must reverse them back."""
    mats = m.materials()
    blob = bytearray()
    views, accessors, meshes, nodes = [], [], [], []
    for group_tris in runs(m.t, lambda t: t[4]):
        g = group_tris[0][4]
        offset = translate_groups.get(g, (0.0, 0.0, 0.0))
        used = sorted({i for t in group_tris for i in t[:3]})
        local = {v: n for n, v in enumerate(used)}
        pts = [[m.v[v][c] - offset[c] for c in range(3)] for v in used]
        mirrored = g in mirror_groups
        if mirrored:
            pts = [[p[0], -p[1], p[2]] for p in pts]
        pos_off = len(blob)
        for p in pts:
            blob += struct.pack('<3f', *p)
        views.append({'buffer': 0, 'byteOffset': pos_off, 'byteLength': 12 * len(pts),
                      'target': 34962})
        accessors.append({'bufferView': len(views) - 1, 'componentType': 5126,
                          'count': len(pts), 'type': 'VEC3',
                          'min': [min(p[c] for p in pts) for c in range(3)],
                          'max': [max(p[c] for p in pts) for c in range(3)]})
        pos_acc = len(accessors) - 1
        prims = []
        for run in runs(group_tris, lambda t: t[3]):
            idx_off = len(blob)
            for t in run:
                order = (t[0], t[2], t[1]) if mirrored else t[:3]
                blob += struct.pack('<3H', *(local[i] for i in order))
            while len(blob) % 4:
                blob += b'\0'
            views.append({'buffer': 0, 'byteOffset': idx_off, 'byteLength': 6 * len(run),
                          'target': 34963})
            accessors.append({'bufferView': len(views) - 1, 'componentType': 5123,
                              'count': 3 * len(run), 'type': 'SCALAR'})
            prims.append({'attributes': {'POSITION': pos_acc}, 'indices': len(accessors) - 1,
                          'material': mats.index(run[0][3]), 'mode': 4})
        meshes.append({'name': g, 'primitives': prims})
        node = {'name': g, 'mesh': len(meshes) - 1}
        if g in translate_groups:
            node['translation'] = list(offset)
        if mirrored:
            node['scale'] = [1.0, -1.0, 1.0]
        nodes.append(node)
    doc = {
        'asset': {'version': '2.0', 'generator': 'umbra tools/make-test-meshes.py'},
        'scene': 0,
        'scenes': [{'nodes': list(range(len(nodes)))}],
        'nodes': nodes,
        'meshes': meshes,
        'materials': [{'name': n, 'pbrMetallicRoughness': {
            'baseColorFactor': list(COLOURS.get(n, (0.7, 0.7, 0.7))) + [1.0],
            'metallicFactor': 0.0}} for n in mats],
        'accessors': accessors,
        'bufferViews': views,
        'buffers': [{'byteLength': len(blob), 'uri': 'data:application/octet-stream;base64,' +
                     base64.b64encode(bytes(blob)).decode()}],
    }
    return json.dumps(doc, indent=1) + '\n'


def collada(m):
    """COLLADA 1.4.1: one geometry per group, one <triangles> per material run."""
    mats = m.materials()
    out = ['<?xml version="1.0" encoding="utf-8"?>',
           '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">',
           ' <asset><contributor><authoring_tool>umbra tools/make-test-meshes.py</authoring_tool>'
           '</contributor><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>',
           ' <library_effects>']
    for n in mats:
        r, g, b = COLOURS.get(n, (0.7, 0.7, 0.7))
        out.append('  <effect id="%s-fx"><profile_COMMON><technique sid="common"><lambert>'
                   '<diffuse><color>%.3f %.3f %.3f 1</color></diffuse></lambert></technique>'
                   '</profile_COMMON></effect>' % (n, r, g, b))
    out.append(' </library_effects>')
    out.append(' <library_materials>')
    for n in mats:
        out.append('  <material id="%s" name="%s"><instance_effect url="#%s-fx"/></material>'
                   % (n, n, n))
    out.append(' </library_materials>')
    out.append(' <library_geometries>')
    groups = runs(m.t, lambda t: t[4])
    for group_tris in groups:
        g = group_tris[0][4]
        used = sorted({i for t in group_tris for i in t[:3]})
        local = {v: n for n, v in enumerate(used)}
        coords = ' '.join(fmt(c) for v in used for c in m.v[v])
        out.append('  <geometry id="%s-geom" name="%s"><mesh>' % (g, g))
        out.append('   <source id="%s-pos"><float_array id="%s-pos-array" count="%d">%s'
                   '</float_array><technique_common><accessor source="#%s-pos-array" count="%d"'
                   ' stride="3"><param name="X" type="float"/><param name="Y" type="float"/>'
                   '<param name="Z" type="float"/></accessor></technique_common></source>'
                   % (g, g, 3 * len(used), coords, g, len(used)))
        out.append('   <vertices id="%s-vtx"><input semantic="POSITION" source="#%s-pos"/>'
                   '</vertices>' % (g, g))
        for run in runs(group_tris, lambda t: t[3]):
            idx = ' '.join(str(local[i]) for t in run for i in t[:3])
            out.append('   <triangles material="%s" count="%d"><input semantic="VERTEX" '
                       'source="#%s-vtx" offset="0"/><p>%s</p></triangles>'
                       % (run[0][3], len(run), g, idx))
        out.append('  </mesh></geometry>')
    out.append(' </library_geometries>')
    out.append(' <library_visual_scenes><visual_scene id="scene" name="scene">')
    for group_tris in groups:
        g = group_tris[0][4]
        binds = ''.join('<instance_material symbol="%s" target="#%s"/>' % (n, n)
                        for n in sorted({t[3] for t in group_tris}))
        out.append('  <node id="%s" name="%s"><instance_geometry url="#%s-geom"><bind_material>'
                   '<technique_common>%s</technique_common></bind_material></instance_geometry>'
                   '</node>' % (g, g, g, binds))
    out.append(' </visual_scene></library_visual_scenes>')
    out.append(' <scene><instance_visual_scene url="#scene"/></scene>')
    out.append('</COLLADA>')
    return '\n'.join(out) + '\n'


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    outdir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, '..', 'meshes', 'generated')
    os.makedirs(outdir, exist_ok=True)
    hdr = ['generated by tools/make-test-meshes.py (see meshes/generated/PROVENANCE.md)']
    p = lambda name: os.path.join(outdir, name)

    s = sat()
    write(p('sat.obj'), obj_text(s, 'sat.mtl', hdr))
    write(p('sat.mtl'), mtl_text(s.materials()))
    write(p('sat_flipped.obj'), obj_text(sat_flipped(), 'sat.mtl',
                                         hdr + ['bus +x face (triangles 2, 3) wound inwards on purpose']))
    write(p('sat_ascii.stl'), stl_ascii(s, 'sat'))
    write(p('sat_binary.stl'), stl_binary(s, 'sat'))
    write(p('sat.ply'), ply_ascii(s, hdr))
    write(p('sat.gltf'), gltf(s, {'array_py': (0.0, 1.6, 0.0), 'array_my': (0.0, -1.6, 0.0)}))
    write(p('sat.dae'), collada(s))
    write(p('sat_mirror.gltf'), gltf(s, {'array_py': (0.0, 1.6, 0.0)}, ('array_my',)))

    ps = plate_shadow()
    write(p('plate_shadow.obj'), obj_text(ps, 'plate_shadow.mtl', hdr))
    write(p('plate_shadow.mtl'), mtl_text(ps.materials()))

    ob = box_open()
    write(p('box_open.obj'), obj_text(ob, 'sat.mtl', hdr))

    c = cube()
    write(p('cube.obj'), obj_text(c, 'sat.mtl', hdr))
    # degenerate.obj: the cube + a zero-area triangle (repeated vertex), a collinear
    # triangle (three points on one edge), and a duplicate of triangle 0.
    extra_v = ['v 0.5 0 0']
    extra_f = ['g junk', 'usemtl bus_mli', 'f 1 1 2', 'f 1 9 2', 'f %d %d %d' % tuple(
        i + 1 for i in c.t[0][:3])]
    text = obj_text(c, 'sat.mtl', hdr + ['cube + zero-area (12), collinear (13), duplicate (14)'])
    text = text.replace('g cube', '\n'.join(extra_v) + '\ng cube', 1)
    write(p('degenerate.obj'), text + '\n'.join(extra_f) + '\n')
    # nan_vertex.obj: the cube with vertex 7 (1-based, line given in the error) = nan
    text = obj_text(c, 'sat.mtl', hdr + ['vertex 7 is NaN on purpose'])
    lines = text.split('\n')
    vlines = [n for n, line in enumerate(lines) if line.startswith('v ')]
    lines[vlines[6]] = 'v nan 1 1'
    write(p('nan_vertex.obj'), '\n'.join(lines))


if __name__ == '__main__':
    main()
