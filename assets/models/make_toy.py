#!/usr/bin/env python3
"""Writes toy.gltf: a small two-material model (a rounded box body and a sphere head, each with
its own StandardMaterial base colour) for the glTF workflow (`bevy_badf::scene::BadfScene`), the
showcase and the tests. Run from this folder: `python3 make_toy.py`."""
import base64, json, math, struct

def uv_sphere(radius, center, sectors=32, stacks=16):
    pos, nor, idx = [], [], []
    for i in range(stacks + 1):
        phi = math.pi * i / stacks
        for j in range(sectors + 1):
            th = 2 * math.pi * j / sectors
            n = (math.sin(phi) * math.cos(th), math.cos(phi), math.sin(phi) * math.sin(th))
            nor.append(n)
            pos.append(tuple(c + radius * x for c, x in zip(center, n)))
    for i in range(stacks):
        for j in range(sectors):
            a = i * (sectors + 1) + j
            b = a + sectors + 1
            idx += [a, a + 1, b, a + 1, b + 1, b]
    return pos, nor, idx

def superellipsoid(size, center, e=0.25, sectors=32, stacks=16):
    """A rounded box: |x|^(2/e) + … = 1, normals from the implicit gradient."""
    pos, nor, idx = [], [], []
    sgnpow = lambda v, p: math.copysign(abs(v) ** p, v)
    for i in range(stacks + 1):
        phi = -math.pi / 2 + math.pi * i / stacks
        for j in range(sectors + 1):
            th = -math.pi + 2 * math.pi * j / sectors
            cp, sp, ct, st = math.cos(phi), math.sin(phi), math.cos(th), math.sin(th)
            x, y, z = sgnpow(cp, e) * sgnpow(ct, e), sgnpow(sp, e), sgnpow(cp, e) * sgnpow(st, e)
            g = [sgnpow(x, 2 / e - 1), sgnpow(y, 2 / e - 1), sgnpow(z, 2 / e - 1)]
            g = [g[0] / size[0], g[1] / size[1], g[2] / size[2]]
            l = math.sqrt(sum(v * v for v in g)) or 1.0
            nor.append(tuple(v / l for v in g))
            pos.append((center[0] + size[0] * x, center[1] + size[1] * y, center[2] + size[2] * z))
    for i in range(stacks):
        for j in range(sectors):
            a = i * (sectors + 1) + j
            b = a + sectors + 1
            idx += [a, b, a + 1, a + 1, b, b + 1]
    return pos, nor, idx

def main():
    parts = [
        ("Body", superellipsoid((0.55, 0.45, 0.4), (0.0, -0.25, 0.0)), [0.80, 0.22, 0.16, 1.0]),
        ("Head", uv_sphere(0.38, (0.0, 0.55, 0.0)), [0.16, 0.55, 0.70, 1.0]),
    ]
    blob, views, accessors, meshes, materials, nodes = b"", [], [], [], [], []
    for k, (name, (pos, nor, idx), color) in enumerate(parts):
        for data, kind, comp, target in (
            (pos, "VEC3", 5126, 34962), (nor, "VEC3", 5126, 34962), (idx, "SCALAR", 5125, 34963)):
            raw = b"".join(struct.pack("<3f", *v) for v in data) if kind == "VEC3" \
                else struct.pack(f"<{len(data)}I", *data)
            views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(raw), "target": target})
            acc = {"bufferView": len(views) - 1, "componentType": comp, "count": len(data), "type": kind}
            if kind == "VEC3" and data is pos:
                acc["min"] = [min(v[i] for v in data) for i in range(3)]
                acc["max"] = [max(v[i] for v in data) for i in range(3)]
            accessors.append(acc)
            blob += raw
        a = 3 * k
        meshes.append({"name": name, "primitives": [{"attributes": {"POSITION": a, "NORMAL": a + 1},
                                                    "indices": a + 2, "material": k}]})
        materials.append({"name": name, "pbrMetallicRoughness": {"baseColorFactor": color,
                                                                 "metallicFactor": 0.0}})
        nodes.append({"name": name, "mesh": k})
    doc = {
        "asset": {"version": "2.0", "generator": "bevy_badf make_toy.py"},
        "scene": 0, "scenes": [{"nodes": [0, 1]}], "nodes": nodes, "meshes": meshes,
        "materials": materials, "accessors": accessors, "bufferViews": views,
        "buffers": [{"byteLength": len(blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
    }
    with open("toy.gltf", "w") as f:
        json.dump(doc, f)


if __name__ == "__main__":
    main()
