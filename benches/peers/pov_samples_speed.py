#!/usr/bin/python3
"""Speed on POV-Ray's sample scenes that agree: each rendered at 1280x960
on 2 threads by POV-Ray 3.7 (its own parse + trace seconds) and by
blobtree (the whole process: parse, build, trace, PNG), one after the
other. Prints each scene's ratio blobtree / POV-Ray, then the median and
the largest, as issue 26's speed target reads them.

    benches/peers/pov_samples_speed.py REPORT.json [--timeout S]

REPORT.json is tools/pov_samples.py's report; its agreeing scenes are
timed. Needs povray, povray-includes, povray-examples and a release build
(cargo build --release -p blobtree-cli).
"""
import argparse, json, re, statistics, subprocess, tempfile, time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
EXAMPLES = Path("/usr/share/doc/povray/examples")
INCLUDE = "/usr/share/povray-3.7/include"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("report", type=Path)
    ap.add_argument("--timeout", type=int, default=300)
    a = ap.parse_args()
    scenes = [r["scene"] for r in json.loads(a.report.read_text()) if r["status"] == "agrees"]
    out = Path(tempfile.mkdtemp())
    rows = []
    for s in scenes:
        scene = EXAMPLES / s
        try:
            p = subprocess.run(["povray", f"+I{scene}", f"+O{out}/pov.png", "+W1280", "+H960",
                                "-A", "-D", "+FN", "File_Gamma=1.0", "+WT2", f"+L{INCLUDE}",
                                f"+L{scene.parent}", "+KFI1", "+KFF1"],
                               cwd=scene.parent, capture_output=True, text=True, timeout=a.timeout)
            log = p.stdout + p.stderr
            pov = sum(float(m) for m in re.findall(r"(?:Parse|Trace) Time:.*\(([\d.]+) seconds\)", log))
            t = time.perf_counter()
            subprocess.run([str(ROOT / "target/release/blobtree"), "render", str(scene), "--size",
                            "1280x960", "--threads", "2", "--linear", "-o", str(out / "ours.png")],
                           cwd=scene.parent, capture_output=True, timeout=a.timeout, check=True)
            ours = time.perf_counter() - t
        except (subprocess.TimeoutExpired, subprocess.CalledProcessError) as e:
            print(f"{s}: {type(e).__name__}")
            continue
        ratio = ours / max(pov, 1e-3)
        rows.append((s, pov, ours, ratio))
        print(f"{s}: POV-Ray {pov:.3f} s, blobtree {ours:.3f} s, ratio {ratio:.2f}", flush=True)
    ratios = [r[3] for r in rows]
    worst = max(rows, key=lambda r: r[3])
    print(f"scenes {len(rows)}; ratio median {statistics.median(ratios):.2f}, "
          f"largest {worst[3]:.2f} ({worst[0]})")


main()
