"""The command line of `python -m dimrig figures`: its options, the runs of the figures asked
for, their drawing, and the index of the output folder (README.md)."""

import argparse
import sys
from importlib import resources
from pathlib import Path

from ..infra.executors import ExecutorError, make_executor
from ..infra.runs import Cache, RunsFailed, cached, compute, package_version
from ..worlds import ENGINES, book_engine, installed
from . import FIGURES
from .output import torn


class _OneLineParser(argparse.ArgumentParser):
    """Bad arguments get one line of error and exit status 2, no usage dump."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _jobs(text):
    try:
        jobs = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if jobs < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {jobs}")
    return jobs


def _parse(argv):
    parser = _OneLineParser(
        prog="python -m dimrig figures", description="Regenerate the paper's figures."
    )
    parser.add_argument("--quick", action="store_true", help="short runs, for a first look")
    parser.add_argument("--only", default=None, help="comma-separated figure names, e.g. fig3,fig7")
    parser.add_argument(
        "--out",
        default=None,
        help="output folder (default: figures, or figures/mujoco for the book on MuJoCo)",
    )
    parser.add_argument(
        "--jobs", type=_jobs, default=None, help="parallel runs (default: one per core)"
    )
    parser.add_argument(
        "--executor",
        default="process",
        help="serial, process (default), dask-local, or dask://host:port",
    )
    parser.add_argument("--force", action="store_true", help="recompute cached runs")
    parser.add_argument(
        "--cache", default=".cache/runs", help="where results are kept (default: .cache/runs)"
    )
    parser.add_argument(
        "--paper-scale",
        action="store_true",
        help="the cloth figures at the paper's 45 x 45 nodes, into their own files (hours)",
    )
    args = parser.parse_args(argv)
    known = [figure.name for figure in FIGURES]
    if args.only is None:
        args.only = [f.name for f in FIGURES if f.paper_scale == args.paper_scale]
    else:
        args.only = [name.strip() for name in args.only.split(",") if name.strip()]
        if args.paper_scale:  # --paper-scale --only fig7 means fig7-paper-scale
            scaled = {f.name for f in FIGURES if f.paper_scale}
            args.only = [
                f"{n}-paper-scale" if f"{n}-paper-scale" in scaled else n for n in args.only
            ]
        unknown = [name for name in args.only if name not in known]
        if unknown or not args.only:
            parser.error(
                f"--only: unknown figure {', '.join(unknown) or '(none given)'}; "
                f"choose from {', '.join(known)}"
            )
    return parser, args


def differences():
    """The fixed prose of the index's "Where ours differ from the paper's" (differences.md),
    followed in the index by a line per figure computed from its runs."""
    return resources.files(__package__).joinpath("differences.md").read_text(encoding="utf-8")


UNRECORDED = "not recorded (made before the index named its engine and versions)"


def engines_of(figure, engine):
    """The engines whose runs make `figure` when the book runs on `engine`."""
    return (engine,) if figure.engines is None else figure.engines


def made_with(figure, engine):
    """What made `figure`'s runs, for its row of the index: the engines (or the planar rope's
    pymunk) and numpy, with their versions."""
    simulators = [(ENGINES[e].title, ENGINES[e].package) for e in engines_of(figure, engine)]
    parts = [f"{title} {package_version(package)}" for title, package in simulators]
    return " and ".join(parts or [f"pymunk {package_version('pymunk')}"]) + (
        f", numpy {package_version('numpy')}"
    )


def missing_engines(figure, engine):
    """The engines `figure` needs that are not installed here."""
    return [e for e in engines_of(figure, engine) if not installed(e)]


def _skipped(missing):
    """A row's sentence for a figure not made because engines are missing."""
    titles = " and ".join(ENGINES[e].title for e in missing)
    extras = ",".join(ENGINES[e].extra for e in missing)
    return f"not made: it needs {titles}, not installed here (pip install 'dimrig[{extras}]')"


def default_out(engine):
    """The folder `make figures` writes for the book on `engine`: figures/ for pybullet's (the
    committed figures), a folder of its own, with its own index, for any other."""
    return Path("figures") if engine == "bullet" else Path("figures") / engine


def _index(made, quick, previous="", engine="bullet", skipped=None):
    """The index of figures/: a row per figure, then where ours differ from the paper's, a
    line per figure. A figure not made in this run keeps the row and the line an earlier run
    wrote for it (in `previous`, the old index), so `--only` updates rows. `made` holds what
    each made figure wrote and showed and what made it; `skipped`, the engines each figure
    not made lacked."""
    skipped = skipped or {}
    earlier, earlier_differs = {}, {}
    names = {figure.name for figure in FIGURES}  # a row is a figure's by its registered name
    for line in previous.splitlines():
        cells = line.split(" | ")
        if len(cells) >= 3 and cells[0][2:] in names:
            # a row from before the index named what made each figure gets a column saying so
            earlier[cells[0][2:]] = line if len(cells) >= 5 else f"{line} {UNRECORDED} |"
        if line.startswith("- **") and "**: " in line:
            earlier_differs[line[4 : line.index("**: ")]] = line
    lines = [
        "# The paper's figures, regenerated",
        "",
        "Written by `make figures` (`python -m dimrig figures`); do not edit by hand."
        + (" These are the `--quick` versions: short runs." if quick else ""),
        "",
        f"The book's engine for these figures: {ENGINES[engine].title}"
        + (
            "; the figures the chapters show by default, in figures/, are pybullet's."
            if engine != "bullet"
            else "."
        )
        + " The last column names what made each figure, with its version.",
        "",
        "| figure | the paper's caption | ours | what ours shows | made with |",
        "| --- | --- | --- | --- | --- |",
    ]
    differs = []
    for figure in FIGURES:
        if figure.name in made:
            paths, shows, compared, what = made[figure.name]
            status = ", ".join(f"`{Path(path).name}`" for path in paths) + f" | {shows} | {what}"
            differs.append(f"- **{figure.name}**: {compared}")
        elif figure.name in skipped:
            status = f"- | {_skipped(skipped[figure.name])} | -"
        elif figure.name in earlier:
            lines.append(earlier[figure.name])
            if figure.name in earlier_differs:
                differs.append(earlier_differs[figure.name])
            continue
        else:
            status = f"not made yet | made by {figure.made_by}; not requested in this run | -"
        lines.append(f"| {figure.name} | {figure.caption} | {status} |")
    return "\n".join(lines) + "\n\n" + differences() + "\n" + "\n".join(differs) + "\n"


def main(argv=None):
    parser, args = _parse(argv)
    import matplotlib

    matplotlib.use("Agg")  # files only, no display: set once, before any figure is made
    try:
        engine = book_engine()
    except ValueError as error:
        parser.error(str(error))
    out = default_out(engine) if args.out is None else Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    requested = [figure for figure in FIGURES if figure.name in args.only]
    skipped = {f.name: missing_engines(f, engine) for f in requested if missing_engines(f, engine)}
    for name, missing in skipped.items():
        print(f"{name}: {_skipped(missing)}")
    print(
        f"the figures on {ENGINES[engine].title} {package_version(ENGINES[engine].package) or ''}"
        f" into {out}/" + ("" if engine == "bullet" else ", with their own index")
    )
    cache = Cache(args.cache)
    made, fresh = {}, set()  # fresh: runs computed in this invocation, forced only once
    try:
        executor = make_executor(args.executor, args.jobs)
    except ExecutorError as error:
        parser.error(str(error))
    with executor:  # entered at once: nothing can fail between making it and closing it
        wanted = [figure for figure in requested if figure.name not in skipped]
        # Every requested figure's runs in one sweep first, so that no worker idles while the
        # last runs of one figure finish before the next figure's start; the figures then
        # find them in the cache (and in `fresh`, under --force).
        everything = [run for figure in wanted for run in figure.runs(args.quick).values()]
        failed = None
        try:
            compute(
                everything,
                executor=executor,
                cache=cache,
                force=args.force,
                fresh=fresh,
                progress="runs",
                keep=False,
            )
        except RunsFailed as error:  # draw what can be drawn, then say what failed
            failed = error
            print(f"{error}; the figures whose runs are all done are drawn", file=sys.stderr)
        for figure in wanted:
            named = figure.runs(args.quick)
            if failed is not None and not cached(list(named.values()), cache):
                print(f"{figure.name}: not drawn, some of its runs failed", file=sys.stderr)
                continue
            computed = compute(
                list(named.values()),
                executor=executor,
                cache=cache,
                force=args.force,
                fresh=fresh,
                progress=figure.name,
            )
            results = dict(zip(named, computed, strict=True))  # by the names the figure gave
            paths, shows, compared = figure.draw(out, args.quick, results)
            tore = torn(results)
            shows = f"{shows}; {tore}" if tore else shows
            made[figure.name] = (paths, shows, compared, made_with(figure, engine))
            print(f"{figure.name}: wrote {', '.join(str(p) for p in made[figure.name][0])}")
    index = out / "README.md"
    previous = index.read_text() if index.exists() else ""
    index.write_text(_index(made, args.quick, previous, engine, skipped))
    print(f"{len(made)} of {len(args.only)} figures made; index in {out / 'README.md'}")
    return 0 if failed is None else 1


if __name__ == "__main__":
    sys.exit(main())
