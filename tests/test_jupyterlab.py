"""Chapter 8 in JupyterLab, in a real headless browser, as a student meets it: JupyterLab on
loopback, the chapter run from the Run menu (short, DIMRIG_TEST=browser, with its panel shown),
no traceback in any output, the panel driven through a press, a catch-up and close, then a
live view left open when the kernel is shut down: no server may outlive it."""

import json
import os
import re
import secrets
import shutil
import subprocess
import sys
import time
import urllib.request
from contextlib import contextmanager
from pathlib import Path

import pytest
from helpers import CHROMIUM, meshcat_servers, needs_chromium, processes

sync_playwright = pytest.importorskip("playwright.sync_api").sync_playwright

CHAPTER = "08-collaborative-folding.ipynb"
BOOK = Path(__file__).resolve().parents[1] / "book"
RHO = re.compile(r"rho \d+\.\d\d m")


@contextmanager
def jupyterlab(folder, windowing=None):
    """JupyterLab serving `folder` on 127.0.0.1, its settings and state kept in `folder`'s
    parent, with its notebook windowing mode `windowing` ("none": every cell in the page;
    None: JupyterLab's default, as a student has it); yields (url with the token, token);
    stopped on the way out."""
    state = folder.parent
    settings = state / "settings" / "@jupyterlab"
    chosen = {"apputils-extension/notification": {"fetchNews": "false", "checkForUpdates": False}}
    if windowing is not None:
        chosen["notebook-extension/tracker"] = {"windowingMode": windowing}
    for name, value in chosen.items():
        (settings / name).parent.mkdir(parents=True, exist_ok=True)
        (settings / f"{name}.jupyterlab-settings").write_text(json.dumps(value))
    token = secrets.token_hex(16)
    env = dict(
        os.environ,
        DIMRIG_TEST="browser",
        JUPYTER_CONFIG_DIR=str(state / "config"),
        JUPYTER_RUNTIME_DIR=str(state / "runtime"),
        JUPYTERLAB_SETTINGS_DIR=str(state / "settings"),
        JUPYTERLAB_WORKSPACES_DIR=str(state / "workspaces"),
    )
    log = open(state / "jupyterlab.log", "w")
    lab = subprocess.Popen(
        [
            *(sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root"),
            *("--ServerApp.ip=127.0.0.1", "--ServerApp.port=0"),
            f"--IdentityProvider.token={token}",
            f"--ServerApp.root_dir={folder}",
        ],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    try:
        deadline = time.monotonic() + 120
        while not list((state / "runtime").glob("jpserver-*.json")):
            assert lab.poll() is None, (state / "jupyterlab.log").read_text()
            assert time.monotonic() < deadline, "JupyterLab did not start in 2 minutes"
            time.sleep(0.2)
        info = json.loads(next((state / "runtime").glob("jpserver-*.json")).read_text())
        assert info["url"].startswith("http://127.0.0.1:")
        yield info["url"], token
    finally:
        lab.terminate()
        try:
            lab.wait(timeout=30)
        except subprocess.TimeoutExpired:
            lab.kill()
            lab.wait()
        log.close()


def api(url, token, path, method="GET"):
    request = urllib.request.Request(
        url + path, method=method, headers={"Authorization": f"token {token}"}
    )
    with urllib.request.urlopen(request, timeout=30) as response:
        body = response.read()
    return json.loads(body) if body else None


def all_cells_ran(page):
    """True once every code cell shows an execution count: the kernel has run them all."""
    return page.evaluate(
        """() => {
            const prompts = [...document.querySelectorAll('.jp-CodeCell .jp-InputPrompt')];
            return prompts.length > 0 && prompts.every(p => /\\[\\d+\\]/.test(p.textContent));
        }"""
    )


def click_and_wait(page, button, status):
    """Click a panel button and wait until the kernel's answer changes the status line."""
    before = status.inner_text()
    button.click()
    page.wait_for_function(
        "([element, before]) => element.textContent !== before",
        arg=[status.element_handle(), before],
        timeout=120_000,
    )
    return status.inner_text()


@contextmanager
def chapter_run_in_jupyterlab(tmp_path, chapter, windowing=None):
    """A browser page on `chapter` (a copy in tmp_path) in JupyterLab (`windowing` as for
    `jupyterlab`), after Run All Cells has run every cell with no traceback or error on
    stderr; yields (page, url, token)."""
    folder = tmp_path / "book"
    folder.mkdir()
    shutil.copy(BOOK / chapter, folder)  # JupyterLab saves outputs into its copy, not book/
    with jupyterlab(folder, windowing) as (url, token), sync_playwright() as playwright:
        browser = playwright.chromium.launch(
            executable_path=CHROMIUM or "chromium",
            args=["--no-sandbox", "--disable-gpu", "--use-gl=swiftshader"],
        )
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.goto(f"{url}lab/tree/{chapter}?token={token}")
        page.get_by_text("Python 3 (ipykernel) | Idle").wait_for(timeout=120_000)
        page.get_by_role("menuitem", name="Run", exact=True).click()
        page.get_by_text("Run All Cells", exact=True).click()
        deadline = time.monotonic() + 300
        while not all_cells_ran(page):
            assert time.monotonic() < deadline, f"{chapter} did not run in 5 minutes"
            time.sleep(1)
        errors = page.locator(
            ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']"
        ).all_inner_texts()
        assert not [text for text in errors if "Traceback" in text or "Error" in text], errors
        yield page, url, token
        browser.close()


@needs_chromium
def test_chapter_1s_animation_shows_its_first_frame_and_plays_on_the_first_click(tmp_path):
    with chapter_run_in_jupyterlab(tmp_path, "01-diminishing-rigidity.ipynb") as (page, *_):
        animation = page.locator(".animation").first
        animation.scroll_into_view_if_needed()
        frame = animation.locator("img")
        page.wait_for_timeout(500)  # what a student sees before touching anything
        shown = frame.bounding_box()
        assert shown["width"] > 300 and shown["height"] > 200, f"the first frame is {shown}"
        first = frame.get_attribute("src")
        play = animation.get_by_role("button", name="Play", exact=True)
        below = play.bounding_box()["y"] - frame.bounding_box()["y"]  # the page may scroll
        play.click()
        page.wait_for_function(
            "([img, first]) => img.src !== first", arg=[frame.element_handle(), first]
        )
        assert play.bounding_box()["y"] - frame.bounding_box()["y"] == below, "the buttons moved"
        size = frame.bounding_box()
        assert (size["width"], size["height"]) == (shown["width"], shown["height"])


@needs_chromium
def test_chapter_8_in_jupyterlab_runs_its_panel_closes_and_leaves_no_server(tmp_path):
    servers_before = meshcat_servers()
    with chapter_run_in_jupyterlab(tmp_path, CHAPTER, windowing="none") as (page, url, token):
        replays = page.locator(".jp-OutputArea-output iframe")
        assert replays.count() >= 1  # the scripted fold's replay, and the run's
        for replay in replays.all():
            replay.scroll_into_view_if_needed()
            box = replay.bounding_box()
            assert box["height"] >= 400 and box["width"] >= 400, box  # its size from the start
        panel = page.locator(".jp-Cell").filter(has=page.locator(".widget-button"))
        assert panel.count() == 1
        panel.scroll_into_view_if_needed()
        status = panel.locator(".widget-html-content").last
        buttons = panel.locator(".widget-button")
        assert buttons.count() == 19  # 8 a user gripper, catch up, re-grasp, close
        assert RHO.search(status.inner_text()), status.inner_text()
        assert meshcat_servers() - servers_before, "the live view's server is not running"

        pressed = click_and_wait(page, buttons.filter(has_text="+z").first, status)
        assert RHO.search(pressed) and "re-grasps left: 2" in pressed, pressed
        caught_up = click_and_wait(page, buttons.filter(has_text="robot: catch up"), status)
        assert RHO.search(caught_up), caught_up
        closed = click_and_wait(page, buttons.filter(has_text="close"), status)
        assert closed.startswith("closed") and not RHO.search(closed), closed
        assert all(button.is_disabled() for button in buttons.all())
        assert not meshcat_servers() - servers_before, "close left the view's server running"

        # the cell run again gives a fresh panel and view; then the kernel is shut down under it
        panel.locator(".jp-InputArea-editor").click()
        page.keyboard.press("Shift+Enter")
        page.wait_for_function(
            """() => [...document.querySelectorAll('.widget-html-content')]
                .some(element => /^rho/.test(element.textContent))""",
            timeout=120_000,
        )
        assert meshcat_servers() - servers_before, "the new view's server is not running"
        (kernel,) = api(url, token, "api/kernels")
        api(url, token, f"api/kernels/{kernel['id']}", method="DELETE")
        deadline = time.monotonic() + 10
        while meshcat_servers() - servers_before and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not meshcat_servers() - servers_before, "a view's server outlived its kernel"
    assert not processes(str(tmp_path)), "a kernel or JupyterLab outlived the test"
