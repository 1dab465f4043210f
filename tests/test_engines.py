"""The book's engine: chosen in one place (DIMRIG_ENGINE), optional (nothing imports a
simulator it does not use), and every missing engine or bad name met by one clear error."""

import subprocess
import sys

import pytest
from helpers import needs_mujoco

import dimrig.worlds
from dimrig import worlds
from dimrig.infra import notebook
from dimrig.infra.runs import Run
from dimrig.worlds import EngineMissing, book_engine, engine_world, use_engine


def pretend_missing(monkeypatch, *packages):
    """Make `packages` look uninstalled to dimrig.worlds' checks."""
    real = worlds.find_spec
    monkeypatch.setattr(worlds, "find_spec", lambda name: None if name in packages else real(name))


def test_the_engine_is_read_from_dimrig_engine_and_defaults_to_what_is_installed(monkeypatch):
    monkeypatch.setenv("DIMRIG_ENGINE", "mujoco")
    assert book_engine() == "mujoco"
    monkeypatch.setenv("DIMRIG_ENGINE", "bullet")
    assert book_engine() == "bullet"  # chosen, even where it is missing: a world then says so
    monkeypatch.delenv("DIMRIG_ENGINE")
    pretend_missing(monkeypatch, "pybullet")
    assert book_engine() == "mujoco"
    monkeypatch.setattr(worlds, "find_spec", lambda name: object())
    assert book_engine() == "bullet"


def test_a_bad_engine_name_is_refused_naming_the_choices(monkeypatch):
    monkeypatch.setenv("DIMRIG_ENGINE", "bulet")
    with pytest.raises(ValueError, match=r"DIMRIG_ENGINE must be one of \['bullet', 'mujoco'\]"):
        book_engine()
    with pytest.raises(ValueError, match="DIMRIG_ENGINE"):
        Run("dimrig.experiments:rope_winding", {"iterations": 2})  # decided when the run is made
    with pytest.raises(ValueError, match=r"engine must be one of \['bullet', 'mujoco'\]"):
        use_engine("ode")
    with pytest.raises(ValueError, match="engine must be one of"):
        engine_world("rope", "ode")
    with pytest.raises(ValueError, match="kind must be one of"):
        engine_world("scarf", "mujoco")


def test_use_engine_sets_the_switch_for_this_process_and_its_children(monkeypatch):
    monkeypatch.delenv("DIMRIG_ENGINE", raising=False)
    use_engine("mujoco")
    try:
        assert book_engine() == "mujoco"
        child = subprocess.run(
            [sys.executable, "-c", "from dimrig.worlds import book_engine; print(book_engine())"],
            capture_output=True,
            text=True,
            check=True,
        )
        assert child.stdout.strip() == "mujoco"
    finally:
        monkeypatch.delenv("DIMRIG_ENGINE", raising=False)


def test_a_missing_engine_names_its_extra_and_offers_the_other(monkeypatch):
    pretend_missing(monkeypatch, "pybullet")
    with pytest.raises(EngineMissing) as missing:
        engine_world("rope", "bullet")
    message = str(missing.value)
    assert "pip install 'dimrig[bullet]'" in message and "3.10 and 3.11" in message
    assert "engine='mujoco'" in message and "DIMRIG_ENGINE=mujoco" in message
    assert isinstance(missing.value, ImportError)  # `from dimrig.worlds import ...` raises it
    with pytest.raises(EngineMissing, match=r"ArmRope needs pybullet"):
        engine_world("arm", "bullet")
    pretend_missing(monkeypatch, "pybullet", "mujoco")
    with pytest.raises(EngineMissing, match=r"MuJoCo has wheels .*pip install 'dimrig\[mujoco\]'"):
        engine_world("cloth", "bullet")
    with pytest.raises(EngineMissing, match=r"MujocoRope needs mujoco"):
        dimrig.worlds.MujocoRope  # noqa: B018 (the attribute's import is what is tested)


def test_the_arm_on_mujoco_is_refused_saying_why():
    with pytest.raises(ValueError, match="the arm runs on pybullet only"):
        engine_world("arm", "mujoco")


def test_importing_the_library_imports_no_simulator():
    """`import dimrig` and every package a chapter or the grader imports leave pybullet,
    MuJoCo and pymunk unimported until a world of theirs is asked for."""
    code = (
        "import sys\n"
        "import dimrig, dimrig.experiments, dimrig.figures, dimrig.figures.cli, dimrig.course\n"
        "import dimrig.course.grading, dimrig.exercises, dimrig.viz, dimrig.worlds\n"
        "print(sorted(m for m in ('pybullet', 'mujoco', 'pymunk') if m in sys.modules))\n"
        "dimrig.worlds.RigidWorld\n"
        "print(sorted(m for m in ('pybullet', 'mujoco', 'pymunk') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split("\n")[:2] == ["[]", "[]"], out.stdout


def test_a_run_spells_out_the_engine_it_runs_on(monkeypatch):
    """A Run of an experiment that takes `engine` holds the book's engine in its keywords, so
    that the cache never hands one engine's result to a run on the other."""
    monkeypatch.setenv("DIMRIG_ENGINE", "mujoco")
    on_mujoco = Run("dimrig.experiments:rope_winding", {"iterations": 2})
    monkeypatch.setenv("DIMRIG_ENGINE", "bullet")
    on_bullet = Run("dimrig.experiments:rope_winding", {"iterations": 2})
    assert on_mujoco.kwargs["engine"] == "mujoco" and on_bullet.kwargs["engine"] == "bullet"
    assert on_mujoco.key() != on_bullet.key()
    given = Run("dimrig.experiments:rope_winding", {"iterations": 2, "engine": "mujoco"})
    assert given.key() == on_mujoco.key()  # given or chosen, the same run
    assert "engine" not in Run("dimrig.experiments:planar_winding", {}).kwargs  # no 3D world


@needs_mujoco
def test_experiments_run_on_the_chosen_engine(monkeypatch):
    monkeypatch.setenv("DIMRIG_ENGINE", "mujoco")
    seen = []
    real = worlds._world_class
    monkeypatch.setattr(worlds, "_world_class", lambda name: seen.append(name) or real(name))
    from dimrig.experiments import cloth_spreading, rope_winding

    assert len(rope_winding(iterations=2)) == len(cloth_spreading(iterations=2, n=5)) == 2
    assert seen == ["MujocoRope", "MujocoCloth"]


def test_a_cell_that_needs_a_missing_engine_says_so_and_runs_nothing(monkeypatch, capsys):
    namespace = {}
    pretend_missing(monkeypatch, "pybullet")
    assert not notebook.needs("bullet", "ran = True", namespace)
    assert "ran" not in namespace
    assert "needs pybullet, which is not installed here" in capsys.readouterr().out
    monkeypatch.undo()
    monkeypatch.setattr(worlds, "find_spec", lambda name: object())
    assert notebook.needs("bullet", "ran = 1 + 1", namespace) and namespace["ran"] == 2
    with pytest.raises(ZeroDivisionError):  # a failing cell fails, as it would unmarked
        notebook.needs("bullet", "1 / 0", namespace)


def test_each_chapter_line_names_its_engine(monkeypatch):
    monkeypatch.setenv("DIMRIG_ENGINE", "mujoco")
    line = worlds.engine_line()
    assert line.startswith("This chapter's 3D worlds run on MuJoCo (chosen by DIMRIG_ENGINE")
    assert "DIMRIG_ENGINE=bullet for pybullet" in line
    pretend_missing(monkeypatch, "pybullet")
    monkeypatch.delenv("DIMRIG_ENGINE")
    line = worlds.engine_line()
    assert (
        "MuJoCo (the default" in line and "not installed here: pip install 'dimrig[bullet]'" in line
    )


def test_figures_without_pybullet_are_mujocos_in_a_folder_of_their_own(
    monkeypatch, tmp_path, capsys
):
    """`make figures` with pybullet missing: the book's engine is MuJoCo, the figures that
    need pybullet are listed as not made (no traceback), and the index names what made each."""
    from dimrig.figures import cli

    monkeypatch.delenv("DIMRIG_ENGINE", raising=False)
    pretend_missing(monkeypatch, "pybullet")
    monkeypatch.setattr(cli, "installed", worlds.installed)
    monkeypatch.chdir(tmp_path)
    assert cli.main(["--quick", "--only", "fig1,ext4", "--executor", "serial"]) == 0
    out = capsys.readouterr().out
    assert "ext4: not made: it needs pybullet, not installed here" in out
    index = (tmp_path / "figures" / "mujoco" / "README.md").read_text()
    assert "The book's engine for these figures: MuJoCo" in index
    assert "| ext4 |" in index and "not made: it needs pybullet" in index
    fig1_row = next(line for line in index.splitlines() if line.startswith("| fig1 |"))
    assert fig1_row.endswith(
        "| pymunk "
        + cli.package_version("pymunk")
        + ", numpy "
        + cli.package_version("numpy")
        + " |"
    )
    assert not (tmp_path / "figures" / "fig1-diminishing-rigidity.png").exists()
    assert (tmp_path / "figures" / "mujoco" / "fig1-diminishing-rigidity.png").exists()
