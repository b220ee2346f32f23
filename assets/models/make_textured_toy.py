#!/usr/bin/env python3
"""Writes textured_toy.glb: the textured test model of `tests/suite/gpu_textured.rs` (a glTF binary,
its images in buffer views, as exporters write them). Run from this folder:
`python3 make_textured_toy.py` (needs Pillow, `python3 -m pip install pillow`, for the JPEG).

Three parts, each exercising glTF material inputs a BADF takes (`bevy_badf::material::BadfSurface`):
* Body: a rounded box, its base colour a 16×8 PNG checker with holes (alpha 0 texels: through
  one the inside shows, through the other a hole in the back and the background) under
  alphaMode MASK (cut-off 0.5), double-sided (the inside shows through the holes), a base
  colour factor.
* Head: a sphere, its base colour a JPEG (8×8 stripes) × vertex colours (COLOR_0, a gradient),
  an emissive PNG (one lit patch) × emissiveFactor and a normal map (columns tilted ±35°, rows ±20°; no
  tangents in the file: Bevy's loader generates them), all under one KHR_texture_transform.
* Card: a quad, alphaMode BLEND, its alpha from a 4×4 PNG.
Every sampler is NEAREST with REPEAT wrapping, so the CPU reference reads the same texel as the
GPU away from texel edges."""
import io, json, math, struct
from PIL import Image

from make_toy import superellipsoid, uv_sphere


def with_uv(mesh, sectors=32, stacks=16):
    """UVs of make_toy's grids: u along the sectors, v along the stacks."""
    pos, nor, idx = mesh
    uv = [(j / sectors, i / stacks) for i in range(stacks + 1) for j in range(sectors + 1)]
    return pos, nor, idx, uv


def png(img):
    out = io.BytesIO()
    img.save(out, "PNG")
    return out.getvalue()


def jpeg(img):
    out = io.BytesIO()
    img.save(out, "JPEG", quality=90)
    return out.getvalue()


# Body: a checker of two colours with holes.
body = Image.new("RGBA", (16, 8))
for y in range(8):
    for x in range(16):
        # Two holes in the front face (u ≈ 0.75, v ≈ 0.5); behind the first, one in the back.
        hole = (x, y) in ((12, 4), (11, 3), (3, 4))
        c = (235, 200, 90) if (x + y) % 2 == 0 else (60, 120, 200)
        body.putpixel((x, y), c + ((0,) if hole else (255,)))
# Head: stripes (JPEG, opaque).
head = Image.new("RGB", (8, 8))
for y in range(8):
    for x in range(8):
        head.putpixel((x, y), [(250, 250, 250), (200, 60, 60), (60, 180, 90), (40, 40, 40)][x % 4])
# Head emission: one patch.
glow = Image.new("RGB", (8, 8), (0, 0, 0))
for y in range(3, 6):
    for x in range(5, 7):
        glow.putpixel((x, y), (255, 230, 120))
# Head normal map (tangent space, +Y up): columns tilted ±35° along the tangent (x), rows
# ±20° along the bitangent (y).
bumps = Image.new("RGB", (8, 8))
for y in range(8):
    for x in range(8):
        a = math.tan(math.radians([35, 0, -35, 0][x % 4]))
        b = math.tan(math.radians([20, -20][y % 2]))
        l = math.sqrt(a * a + b * b + 1.0)
        n = (a / l, b / l, 1.0 / l)
        bumps.putpixel((x, y), tuple(round((c * 0.5 + 0.5) * 255) for c in n))
# Card alpha.
card = Image.new("RGBA", (4, 4))
for y in range(4):
    for x in range(4):
        card.putpixel((x, y), (255, 120, 40, [64, 128, 192, 255][x]))

images = [("image/png", png(body)), ("image/jpeg", jpeg(head)), ("image/png", png(glow)),
          ("image/png", png(card)), ("image/png", png(bumps))]

b_pos, b_nor, b_idx, b_uv = with_uv(superellipsoid((0.55, 0.45, 0.4), (0.0, -0.25, 0.0)))
h_pos, h_nor, h_idx, h_uv = with_uv(uv_sphere(0.38, (0.0, 0.55, 0.0)))
h_col = [(1.0, 0.55 + 0.45 * (p[1] - 0.17) / 0.76, 0.8, 1.0) for p in h_pos]
c_pos = [(0.8, -0.5, 0.0), (1.6, -0.5, 0.0), (1.6, 0.5, 0.0), (0.8, 0.5, 0.0)]
c_nor = [(0.0, 0.0, 1.0)] * 4
c_uv = [(0.0, 1.0), (1.0, 1.0), (1.0, 0.0), (0.0, 0.0)]
c_idx = [0, 1, 2, 0, 2, 3]

blob, views, accessors = bytearray(), [], []


def add_view(raw, target=None):
    while len(blob) % 4:
        blob.append(0)
    view = {"buffer": 0, "byteOffset": len(blob), "byteLength": len(raw)}
    if target:
        view["target"] = target
    views.append(view)
    blob.extend(raw)
    return len(views) - 1


def add_accessor(data, kind):
    n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[kind]
    if kind == "SCALAR":
        raw, comp, target = struct.pack(f"<{len(data)}I", *data), 5125, 34963
    else:
        raw = b"".join(struct.pack(f"<{n}f", *v) for v in data)
        comp, target = 5126, 34962
    acc = {"bufferView": add_view(raw, target), "componentType": comp, "count": len(data),
           "type": kind}
    if kind == "VEC3":
        acc["min"] = [min(v[i] for v in data) for i in range(3)]
        acc["max"] = [max(v[i] for v in data) for i in range(3)]
    accessors.append(acc)
    return len(accessors) - 1


def primitive(pos, nor, uv, idx, material, color=None):
    attributes = {"POSITION": add_accessor(pos, "VEC3"), "NORMAL": add_accessor(nor, "VEC3"),
                  "TEXCOORD_0": add_accessor(uv, "VEC2")}
    if color:
        attributes["COLOR_0"] = add_accessor(color, "VEC4")
    return {"attributes": attributes, "indices": add_accessor(idx, "SCALAR"), "material": material}


image_defs = [{"bufferView": add_view(raw), "mimeType": mime} for mime, raw in images]
transform = {"KHR_texture_transform": {"offset": [0.25, 0.0], "scale": [2.0, 1.0]}}
materials = [
    {"name": "Body", "alphaMode": "MASK", "alphaCutoff": 0.5, "doubleSided": True,
     "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.85, 0.8, 1.0],
                              "baseColorTexture": {"index": 0}, "metallicFactor": 0.0}},
    {"name": "Head",
     "pbrMetallicRoughness": {"baseColorTexture": {"index": 1, "extensions": transform},
                              "metallicFactor": 0.0},
     "emissiveTexture": {"index": 2, "extensions": transform},
     "normalTexture": {"index": 4, "extensions": transform},
     "emissiveFactor": [1.0, 0.8, 0.6]},
    {"name": "Card", "alphaMode": "BLEND",
     "pbrMetallicRoughness": {"baseColorTexture": {"index": 3}, "metallicFactor": 0.0}},
]
meshes = [
    {"name": "Body", "primitives": [primitive(b_pos, b_nor, b_uv, b_idx, 0)]},
    {"name": "Head", "primitives": [primitive(h_pos, h_nor, h_uv, h_idx, 1, h_col)]},
    {"name": "Card", "primitives": [primitive(c_pos, c_nor, c_uv, c_idx, 2)]},
]
doc = {
    "asset": {"version": "2.0", "generator": "bevy_badf make_textured_toy.py"},
    "extensionsUsed": ["KHR_texture_transform"],
    "scene": 0, "scenes": [{"nodes": [0, 1, 2]}],
    "nodes": [{"name": m["name"], "mesh": k} for k, m in enumerate(meshes)],
    "meshes": meshes, "materials": materials,
    # REPEAT (10497) wrapping, NEAREST (9728) filters.
    "samplers": [{"magFilter": 9728, "minFilter": 9728, "wrapS": 10497, "wrapT": 10497}],
    "textures": [{"source": k, "sampler": 0} for k in range(len(image_defs))],
    "images": image_defs,
    "accessors": accessors, "bufferViews": views,
    "buffers": [{"byteLength": len(blob)}],
}
while len(blob) % 4:
    blob.append(0)
js = json.dumps(doc, separators=(",", ":")).encode()
js += b" " * (-len(js) % 4)
glb = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(blob))
glb += struct.pack("<II", len(js), 0x4E4F534A) + js
glb += struct.pack("<II", len(blob), 0x004E4942) + bytes(blob)
with open("textured_toy.glb", "wb") as f:
    f.write(glb)
