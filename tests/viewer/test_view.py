"""`mrfmesh view` in headless Chromium (issue 15 item 4): the page draws the meshes (pixels
differ from the background where they project), reports the right counts, and shows a
hostile file name as text without running it.

  python3 test_view.py MRFMESH WORKDIR      (CTest: viewer_chromium)
"""
import os
import shutil
import subprocess
import sys

import matplotlib.image

exe, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
chromium = shutil.which("chromium") or shutil.which("chromium-browser")
if not chromium:
    print("chromium is missing (apt-get install chromium)")
    sys.exit(77)  # CTest: skipped

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--window-size=1000,500", "--virtual-time-budget=5000"]


def run(*args):
    subprocess.run([exe, *args, "-q"], check=True)


def chrome(page, *args):
    r = subprocess.run([chromium, *FLAGS, *args, "file://" + os.path.abspath(page)], capture_output=True, text=True,
                       timeout=120)
    return r.stdout


cube, noisy, smooth, ridges = (os.path.join(work, n) for n in ("cube.off", "noisy.off", "smooth.off", "ridges.obj"))
run("generate", "cube", "-o", cube)
run("noise", cube, "-o", noisy, "--sigma", "0.2")
run("smooth", noisy, "-o", smooth, "--ridges", ridges)
page = os.path.join(work, "view.html")
run("view", noisy, smooth, "--ridges", ridges, "-o", page)
html = open(page, encoding="utf-8").read()
assert "http://" not in html.split("<script>", 1)[0] and 'src="http' not in html, "the page must need no network"

# Drawn: the middle of each half is the mesh (the cube projects there), not the white background.
png = os.path.join(work, "view.png")
chrome(page, "--screenshot=" + png)
image = matplotlib.image.imread(png)[..., :3]
height, width = image.shape[:2]
for cx in (width // 4, 3 * width // 4):
    patch = image[height // 2 - 20:height // 2 + 20, cx - 20:cx + 20]
    assert (abs(patch - 1.0).max(axis=2) > 0.1).mean() > 0.9, f"no mesh drawn around x = {cx}"
corner = image[-20:-10, 20:40]  # inside the left view, away from its border
assert abs(corner - 1.0).max() < 0.05, "the background is not white"

# Counts and the compare numbers, from the DOM after the scripts ran.
dom = chrome(page, "--dump-dom")
assert '<div id="status">drawn</div>' in dom, "the page script did not finish"
assert "602 vertices, 1200 faces" in dom, dom[:2000]
assert "B against A: mean distance" in dom
ridge_lines = sum(1 for line in open(ridges) if line.startswith("l "))
assert f"ridges: {ridges}: {ridge_lines} edges" in dom

# A hostile file name is shown as text and runs nothing.
evil_dir = os.path.join(work, "<")
os.makedirs(evil_dir)
evil = os.path.join(evil_dir, "script><img src=x onerror=alert(1)>.off")
shutil.copy(noisy, evil)
evil_page = os.path.join(work, "evil.html")
subprocess.run([exe, "view", evil, "-o", evil_page, "-q"], check=True)
dom = chrome(evil_page, "--dump-dom")
assert "<img" not in dom, "the file name became markup"
assert "&lt;/script&gt;&lt;img src=x onerror=alert(1)&gt;.off" in dom.replace(work + "/", ""), dom[:3000]
assert '<div id="status">drawn</div>' in dom
print("viewer: drawn, counts and escaping checked")
