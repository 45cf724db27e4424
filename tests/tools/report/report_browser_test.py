#!/usr/bin/env python3
"""Opens a sweep's report.html in headless Chromium from file:// and checks
what a reader sees (tools/report/report_html.hpp).

Usage: report_browser_test.py DIR [--basic] [--screenshot PNG] [--shots FOLDER]

Checks: every section is present; the headline table has every scenario x
paradigm of DIR/summary.csv; every figure has decoded (naturalWidth > 0);
the claims table has one row per claim, each with a verdict; the collision
table sorts by time when its header is clicked; every clip link points to a
file that ffprobe reads as H.264; the console shows no error; a full-page
screenshot is not blank. --basic: only the sections, the figures, the
console and the screenshot (a sweep with failed runs or without clips).
--shots: also viewport screenshots of the top, the claims and the
collision table (for notes). Exit 0 on success, 1 with the failures listed.

Needs Debian's chromium, chromium-driver and python3-selenium (tools/bootstrap).
"""

import csv
import os
import shutil
import subprocess
import sys
import tempfile
import urllib.parse

SECTIONS = ["experiment", "headline", "claims", "figures", "collisions", "runs"]
CLAIMS = 8  # tools/report/claims.cpp PaperClaims()
VERDICTS = {"reproduced", "not reproduced", "opposite", "not enough runs to tell"}


def main(argv):
    args = argv[1:]
    basic = "--basic" in args
    shot = shots = None
    if "--screenshot" in args:
        shot = args[args.index("--screenshot") + 1]
    if "--shots" in args:
        shots = args[args.index("--shots") + 1]
    dir_ = os.path.abspath(args[0])
    page = os.path.join(dir_, "report.html")
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
        return ok

    if not os.path.exists(page):
        print(f"report_browser_test: {page} does not exist", file=sys.stderr)
        return 1
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By

    opts = Options()
    opts.binary_location = "/usr/bin/chromium"
    # as root in CI: no sandbox; no GPU and no /dev/shm on small containers
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1400,1000", "--hide-scrollbars", "--allow-file-access-from-files"]:
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    # Chromium's profile and its temporary files in one folder of ours, removed
    # at the end (it leaves org.chromium.Chromium.* in $TMPDIR otherwise)
    scratch = tempfile.mkdtemp(prefix="asaa_chromium_")
    os.environ["TMPDIR"] = scratch
    opts.add_argument("--user-data-dir=" + os.path.join(scratch, "profile"))
    try:
        driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
    except Exception:
        shutil.rmtree(scratch, ignore_errors=True)
        raise
    try:
        driver.get("file://" + urllib.parse.quote(page))
        # views for notes, as the page opens
        if shots:
            os.makedirs(shots, exist_ok=True)
            driver.set_window_size(1400, 1000)
            driver.execute_script("window.scrollTo(0, 0)")
            driver.save_screenshot(os.path.join(shots, "report_top.png"))
            for name, el in [("report_claims.png", "claims"), ("report_collisions.png", "collisions")]:
                driver.execute_script("document.getElementById(arguments[0]).scrollIntoView()", el)
                driver.save_screenshot(os.path.join(shots, name))
        # every section
        for s in SECTIONS:
            check(len(driver.find_elements(By.ID, s)) == 1, f"section #{s} missing")
        with open(os.path.join(dir_, "summary.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        variants = {r["variant"] for r in rows}
        if len(variants) > 1:
            check(len(driver.find_elements(By.ID, "ablation")) == 1, "section #ablation missing (variants)")
        # the headline table: every scenario x paradigm
        groups = set()
        for r in rows:
            groups.add((r["run_id"].split("__")[0], r["paradigm"]))
        for scenario, paradigm in sorted(groups):
            found = driver.find_elements(
                By.CSS_SELECTOR, f'table.headline[data-scenario="{scenario}"] tr[data-paradigm="{paradigm}"]')
            check(len(found) >= 1, f"headline table: no row {scenario} x {paradigm}")
        # figures decoded
        imgs = driver.find_elements(By.CSS_SELECTOR, "#figures img")
        check(len(imgs) > 0, "no figure")
        for i, img in enumerate(imgs):
            w = driver.execute_script("return arguments[0].complete && arguments[0].naturalWidth", img)
            check(bool(w) and w > 0, f"figure {i} ({img.get_attribute('alt')}) did not decode")
        if not basic:
            # claims: one row per claim, each with a verdict per variant
            claim_rows = driver.find_elements(By.CSS_SELECTOR, "#claims-table tbody tr")
            check(len(claim_rows) == CLAIMS, f"claims table has {len(claim_rows)} rows, expected {CLAIMS}")
            for r in claim_rows:
                v = r.find_elements(By.CSS_SELECTOR, ".verdict")
                check(len(v) >= 1 and all(x.text.strip() in VERDICTS for x in v),
                      f"claim {r.get_attribute('data-claim')}: no verdict")
            # the collision table sorts by time when its header is clicked
            table = driver.find_element(By.ID, "collision-table")
            heads = table.find_elements(By.CSS_SELECTOR, "thead th")
            col = [h.text.strip() for h in heads].index("time (s)")
            body_rows = table.find_elements(By.CSS_SELECTOR, "tbody tr")
            check(len(body_rows) >= 2, f"collision table has {len(body_rows)} rows, expected at least 2")

            def times():
                return driver.execute_script(
                    "return Array.from(document.querySelectorAll('#collision-table tbody tr'))"
                    ".map(r => parseFloat(r.cells[arguments[0]].getAttribute('data-v')))", col)
            before = times()
            heads[col].click()
            up = times()
            check(up == sorted(before), f"not sorted by time after a click: {up}")
            heads[col].click()
            down = times()
            check(down == sorted(before, reverse=True), f"not sorted by time, descending, after a second click: {down}")
            # every clip link: a file that ffprobe reads as H.264
            links = driver.find_elements(By.CSS_SELECTOR, "#collision-table a.clip")
            check(len(links) >= 1, "no clip link")
            for a in links:
                href = a.get_attribute("href")
                path = urllib.parse.unquote(urllib.parse.urlparse(href).path)
                if not check(os.path.isfile(path), f"clip {href}: no such file"):
                    continue
                probe = subprocess.run(
                    ["ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries", "stream=codec_name",
                     "-of", "csv=p=0", path], capture_output=True, text=True)
                check(probe.stdout.strip() == "h264", f"clip {path}: ffprobe says {probe.stdout.strip()!r}, "
                                                      f"{probe.stderr.strip()!r}")
        # the console: no error
        for entry in driver.get_log("browser"):
            check(entry.get("level") != "SEVERE", f"console error: {entry.get('message')}")
        # the full page
        if shot:
            height = driver.execute_script("return document.documentElement.scrollHeight")
            driver.set_window_size(1400, min(max(height + 40, 600), 16000))
            driver.execute_script("window.scrollTo(0, 0)")
            driver.save_screenshot(shot)
            check(not Blank(shot), f"screenshot {shot} is blank")
    finally:
        driver.quit()
        shutil.rmtree(scratch, ignore_errors=True)
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


def Blank(path):
    """True when the PNG at path is one colour (or nearly: < 1% of pixels differ from the first)."""
    from PIL import Image
    img = Image.open(path).convert("RGB")
    small = img.resize((200, max(1, 200 * img.height // img.width)))
    px = list(small.getdata())
    ref = px[0]
    differ = sum(1 for p in px if max(abs(p[0] - ref[0]), abs(p[1] - ref[1]), abs(p[2] - ref[2])) > 16)
    return differ < 0.01 * len(px)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
