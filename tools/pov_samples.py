#!/usr/bin/python3
"""Render POV-Ray 3.7's sample scenes with POV-Ray and with blobtree, and
compare them: how many render, and of those how many agree (silhouette
mask differs on <= 1 % of pixels, mean absolute difference <= 6/255).

Needs povray, the povray-examples and povray-includes packages, numpy and
a release build of blobtree (cargo build --release -p blobtree-cli). Scenes that need
image files or media are skipped, as issue 12 asks, but for height
fields whose images POV-Ray's packages ship (the scene's folder or the
include folder).

    tools/pov_samples.py --out /tmp/samples [-j 2] [--only objects/blob.pov]

Writes OUT/report.json and OUT/report.md, and each scene's pictures under
OUT/<dir>/<name>/ (pov.png, ours.png, pov_alpha.png, ours_alpha.png).

The silhouette is where something hides the background, by each
renderer's own alpha: POV-Ray's over a transparent background and sky
(+UA), blobtree's `render --alpha` (the same rule: a fully clear surface,
such as a CSG cut by a `Clear` solid, hides nothing; a mirror hides what
is behind it whatever it shows).
"""

import argparse
import json
import os
import re
import subprocess
import sys
import zlib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

EXAMPLES = Path("/usr/share/doc/povray/examples")
DIRS = ["objects", "incdemo", "textures", "advanced"]
INCLUDE = "/usr/share/povray-3.7/include"
SIZE = (320, 240)
NEEDS_FILES = re.compile(
    r'\b(image_map|bump_map|material_map|image_pattern|media|density_file)\b'
    r'|"[^"]*\.(png|tga|gif|jpe?g|ppm|pgm|exr|hdr|tiff?|iff|sys|df3)"',
    re.IGNORECASE,
)
MASK_LIMIT = 0.01
MAD_LIMIT = 6.0


def read_png(path):
    """(width, height, channels, bit depth, rows) of a non-interlaced PNG."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    i, idat = 8, b""
    while i < len(data):
        n = int.from_bytes(data[i:i + 4], "big")
        kind = data[i + 4:i + 8]
        body = data[i + 8:i + 8 + n]
        if kind == b"IHDR":
            w, h = int.from_bytes(body[:4], "big"), int.from_bytes(body[4:8], "big")
            depth, ctype = body[8], body[9]
        elif kind == b"IDAT":
            idat += body
        i += 12 + n
    ch = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
    bpp = ch * depth // 8
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pr) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, ch, depth, rows


def pixels(path):
    """numpy array (h, w, ch) of 8-bit samples (16-bit: the high byte)."""
    import numpy as np
    w, h, ch, depth, rows = read_png(path)
    a = np.frombuffer(b"".join(rows), dtype=np.uint8)
    if depth == 16:
        a = a.reshape(h, w, ch, 2)[..., 0]
    return a.reshape(h, w, ch)


def run(cmd, cwd, timeout):
    try:
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout + p.stderr
    except subprocess.TimeoutExpired:
        return 124, f"timed out after {timeout} s"


def shipped_height_fields(text, folder):
    """Whether the scene's only file needs are height field images that
    ship with it (in its folder or POV-Ray's include folder)."""
    if re.search(r"\b(image_map|bump_map|material_map|image_pattern|media|density_file)\b", text):
        return False
    if "height_field" not in text:
        return False
    names = re.findall(r'"([^"]*\.(?:png|tga|gif|jpe?g|ppm|pgm|exr|hdr|tiff?|iff|sys|df3))"', text, re.IGNORECASE)
    return all((folder / n).is_file() or (Path(INCLUDE) / n).is_file() for n in names)


def scene_list(examples):
    out = []
    for d in DIRS:
        for p in sorted((examples / d).rglob("*.pov")):
            out.append(p)
    return out


def one(scene, examples, out, blobtree, timeout):
    rel = scene.relative_to(examples)
    d = out / rel.with_suffix("")
    d.mkdir(parents=True, exist_ok=True)
    text = scene.read_text(errors="replace")
    r = {"scene": str(rel)}
    if NEEDS_FILES.search(text) and not shipped_height_fields(text, scene.parent):
        r["status"] = "skipped"
        r["why"] = NEEDS_FILES.search(text).group(0)
        return r
    w, h = SIZE
    pov = d / "pov.png"
    common = [f"+W{w}", f"+H{h}", "-D", "-A", "+FN", "File_Gamma=1.0",
              f"+L{INCLUDE}", f"+L{scene.parent}", f"+I{scene}", "-GA", "+KFI1", "+KFF1"]
    if not pov.exists():
        rc, log = run(["povray", *common, f"+O{pov}"], scene.parent, timeout)
        if rc != 0 or not pov.exists():
            r["status"] = "pov-failed"
            r["why"] = log.strip().splitlines()[-1:] if log.strip() else ["?"]
            return r
        # The silhouette: the same scene with a transparent background
        # and sky (a later sky_sphere replaces the scene's: POV-Ray draws
        # its sky opaque, which would count every miss as a hit).
        mask = d / "mask.pov"
        mask.write_text(f'#include "{scene}"\nbackground {{ rgbt <0, 0, 0, 1> }}\n'
                        'sky_sphere { pigment { rgbt <0, 0, 0, 1> } }\n')
        masked = [c if not c.startswith("+I") else f"+I{mask}" for c in common]
        run(["povray", *masked, "+UA", f"+O{d / 'pov_alpha.png'}"], scene.parent, timeout)
    ours = d / "ours.png"
    ourcmd = [blobtree, "render", "--size", f"{w}x{h}", "--linear",
              "-L", str(scene.parent), "--alpha", str(d / "ours_alpha.png")]
    rc, log = run([*ourcmd, str(scene), "-o", str(ours)], scene.parent, timeout)
    (d / "ours.log").write_text(log)
    if rc != 0:
        r["status"] = "error"
        errs = [l for l in log.splitlines() if l.startswith("error")]
        r["why"] = errs[0] if errs else log.strip()[-300:]
        return r
    r["warnings"] = sum(1 for l in log.splitlines() if ": warning: " in l)
    import numpy as np
    a = pixels(pov).astype(np.int32)[..., :3]
    b = pixels(ours).astype(np.int32)[..., :3]
    pov_hit = pixels(d / "pov_alpha.png")[..., -1] > 0
    our_hit = pixels(d / "ours_alpha.png")[..., 0] > 0
    r["mask"] = float((pov_hit != our_hit).mean())
    r["mad"] = float(np.abs(a - b).mean())
    r["status"] = "agrees" if r["mask"] <= MASK_LIMIT and r["mad"] <= MAD_LIMIT else "differs"
    return r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--examples", type=Path, default=EXAMPLES)
    ap.add_argument("--blobtree", default=str(Path(__file__).resolve().parent.parent
                                              / "target/release/blobtree"))
    ap.add_argument("-j", type=int, default=os.cpu_count())
    ap.add_argument("--timeout", type=int, default=120)
    ap.add_argument("--only", nargs="*")
    a = ap.parse_args()
    scenes = scene_list(a.examples)
    if a.only:
        scenes = [s for s in scenes if str(s.relative_to(a.examples)) in a.only]
    with ThreadPoolExecutor(a.j) as ex:
        results = list(ex.map(lambda s: one(s, a.examples, a.out, a.blobtree, a.timeout), scenes))
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "report.json").write_text(json.dumps(results, indent=1))
    counts = {}
    for r in results:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    tried = [r for r in results if r["status"] in ("agrees", "differs", "error")]
    rendered = [r for r in tried if r["status"] != "error"]
    agree = [r for r in rendered if r["status"] == "agrees"]
    lines = [f"scenes: {len(results)}; " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())),
             f"render: {len(rendered)}/{len(tried)}; agree: {len(agree)}/{len(tried)}", "",
             "| scene | status | mask % | mean abs diff /255 | why |", "|---|---|---|---|---|"]
    for r in results:
        why = r.get("why", "")
        if isinstance(why, list):
            why = " ".join(why)
        why = str(why).replace("|", "\\|")[:160]
        mask = f"{100 * r['mask']:.2f}" if "mask" in r else ""
        mad = f"{r['mad']:.2f}" if "mad" in r else ""
        lines.append(f"| {r['scene']} | {r['status']} | {mask} | {mad} | {why} |")
    (a.out / "report.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:2]))


if __name__ == "__main__":
    sys.exit(main())
