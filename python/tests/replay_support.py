"""Shared helpers of the replay browser tests (python/tests/test_replay_*.py).

The browser is Debian's chromium (`/usr/bin/chromium`, installed by
scripts/python-env.sh), driven by playwright with a fresh user-data-dir;
no browser is ever downloaded.
"""

import csv
import os
import subprocess
import time
from contextlib import contextmanager
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def armyant_bin():
    return os.environ.get("ARMYANT_BIN") or str(
        Path(__file__).resolve().parents[2] / "target" / "debug" / "armyant"
    )


def armyant(*args, check=True):
    """Runs the CLI; returns the CompletedProcess."""
    p = subprocess.run(
        [armyant_bin(), *map(str, args)], capture_output=True, text=True, timeout=600
    )
    if check and p.returncode != 0:
        raise AssertionError(
            f"armyant {' '.join(map(str, args))} exited {p.returncode}:\n{p.stdout}\n{p.stderr}"
        )
    return p


def rows(path, **match):
    """The rows of a CSV file whose columns equal `match` (as strings)."""
    with open(path, newline="") as f:
        return [
            r
            for r in csv.DictReader(f)
            if all(r[k] == str(v) for k, v in match.items())
        ]


@contextmanager
def chromium(user_data_dir):
    """Debian's chromium, headless, on a fresh user-data-dir."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            str(user_data_dir),
            executable_path=CHROMIUM,
            headless=True,
            args=FLAGS,
            viewport={"width": 1400, "height": 900},
        )
        try:
            yield ctx
        finally:
            ctx.close()


@contextmanager
def new_page(ctx):
    """A page that collects console errors and every request it makes."""
    page = ctx.new_page()
    page.errors = []
    page.on(
        "console",
        lambda m: page.errors.append(m.text) if m.type == "error" else None,
    )
    page.on("pageerror", lambda e: page.errors.append(str(e)))
    # No network: any request that is not a file fails the test.
    page.requests = []
    page.on("request", lambda r: page.requests.append(r.url))
    try:
        yield page
    finally:
        page.close()


def open_replay(page, html):
    """Opens a replay page from file://; returns the seconds until it is drawn."""
    t0 = time.monotonic()
    page.goto(Path(html).resolve().as_uri())
    page.wait_for_selector("body[data-ready='1']", timeout=20000)
    return time.monotonic() - t0


def expected_pixel(data, x, y):
    """Where (x, y) lands on the canvas, by the mapping documented in
    crates/armyant-replay/src/replay.rs (computed here, not by the page)."""
    w, h = data["canvas"]
    m = data["margin"]
    x0, y0, x1, y1 = data["view"]
    s = min((w - 2 * m) / (x1 - x0), (h - 2 * m) / (y1 - y0))
    ox = m + ((w - 2 * m) - s * (x1 - x0)) / 2
    oy = m + ((h - 2 * m) - s * (y1 - y0)) / 2
    return ox + s * (x - x0), h - (oy + s * (y - y0))


def pixel(page, px, py):
    """The canvas's RGB at pixel (px, py)."""
    return tuple(
        page.evaluate(
            """([x, y]) => Array.from(document.getElementById('world')
                 .getContext('2d').getImageData(x, y, 1, 1).data).slice(0, 3)""",
            [int(px), int(py)],
        )
    )


def rgb(hex_colour):
    h = hex_colour.lstrip("#")
    return tuple(int(h[i : i + 2], 16) for i in (0, 2, 4))


def check_robot_at(page, data, robot, frame, x, y):
    """Seeks to `frame` and asserts the robot's colour is at (x, y)'s pixel."""
    assert page.evaluate(f"window.armyantReplay.seek({frame})") == frame
    assert int(page.input_value("#seek")) == frame
    px, py = expected_pixel(data, x, y)
    assert 0 <= px < data["canvas"][0] and 0 <= py < data["canvas"][1]
    assert pixel(page, px, py) == rgb(data["robots"][robot]["colour"]), (
        f"robot {data['robots'][robot]['name']} not drawn at ({px:.1f}, {py:.1f}) "
        f"for ({x}, {y}) at frame {frame}"
    )


def check_play_advances(page):
    page.evaluate("window.armyantReplay.seek(0)")
    page.click("#play")
    page.wait_for_function("document.getElementById('seek').value > 0", timeout=5000)
    page.click("#play")  # pause
    assert int(page.input_value("#seek")) > 0


def only_file_requests(page):
    return all(u.startswith("file://") or u.startswith("data:") for u in page.requests)
