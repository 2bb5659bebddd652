"""Every command's output paths are checked before it computes (issue 19 point 6).

A folder where a file is meant, a path under a file, a place that cannot be written or
an unknown extension is one line on stderr naming the option, the path and the fault,
exit 1, and the command never runs; an operating system's error that no check could
foresee is one line too, and Ctrl-C is "interrupted", exit 130.
"""

import argparse
from pathlib import Path

import pytest

import wptskin.cli.parser
from wptskin.cli import main
from wptskin.cli.outputs import OUTPUTS, check_outputs

ROOT = Path(__file__).parents[2]
DESIGN = str(ROOT / "coil_designs" / "kanada2025.toml")
SWEEP = str(ROOT / "coil_designs" / "sweeps" / "width_distance.toml")
TOUCHSTONE = str(ROOT / "measurements" / "wpt-tools_sample.s2p")


@pytest.fixture
def places(tmp_path, make_read_only):
    """A folder, a file, and a read-only folder (None where root cannot make one)."""
    (tmp_path / "folder").mkdir()
    (tmp_path / "file").write_text("x")
    read_only = tmp_path / "read_only"
    read_only.mkdir()
    return tmp_path, make_read_only(read_only)


@pytest.fixture
def never_run(monkeypatch):
    """Every command's work fails the test: the checks must come first."""
    for name in dir(wptskin.cli.parser):
        if name.startswith("run_"):
            monkeypatch.setattr(wptskin.cli.parser, name,
                                lambda args: pytest.fail(f"{args.command} ran"))


CASES = [  # (argv before the path, option, the path under places, the fault)
    (["link", DESIGN, "--spice"], "--spice", "folder",
     "must name a file, not an existing folder"),
    (["link", DESIGN, "--spice"], "--spice", "file/x.cir",
     "must lie in a folder, but '{}' is a file"),
    (["link", DESIGN, "--spice"], "--spice", "x.docx",
     "must end in a SPICE netlist extension (.cir,"),
    (["link", DESIGN, "--spice"], "--spice", "read_only/x.cir",
     "must be in a folder you can write; '{}' is not writable"),
    (["link", DESIGN, "--touchstone"], "--touchstone", "file/z.s5p",
     "must lie in a folder, but '{}' is a file"),
    (["link", DESIGN, "--touchstone"], "--touchstone", "folder",
     "must name a file, not an existing folder"),
    (["ingest", TOUCHSTONE, "-o"], "-o/--output", "file",
     "must be a folder, not an existing file"),
    (["ingest", TOUCHSTONE, "-o"], "-o/--output", "file/out",
     "must lie in a folder, but '{}' is a file"),
    (["ingest", TOUCHSTONE, "-o"], "-o/--output", "read_only/out",
     "must be a folder you can write; '{}' is not writable"),
    (["sweep", SWEEP, "-o"], "-o/--output", "folder",
     "must name a file, not an existing folder"),
    (["sweep", SWEEP, "-o"], "-o/--output", "out.csv",
     "must end in netCDF (.nc, .nc4, .h5)"),
    (["sweep", SWEEP, "-o"], "-o/--output", "file/out.nc",
     "must lie in a folder, but '{}' is a file"),
    (["sweep", SWEEP, "-o"], "-o/--output", "read_only/out.nc",
     "must be in a folder you can write"),
    (["sweep", SWEEP, "--checkpoint"], "--checkpoint", "file",
     "must be a folder, not an existing file"),
    (["sweep", SWEEP, "--checkpoint"], "--checkpoint", "file/cp",
     "must lie in a folder, but '{}' is a file"),
    (["sweep", SWEEP, "--checkpoint"], "--checkpoint", "read_only",
     "must be a folder you can write"),
    (["synthesize", DESIGN, "-o"], "-o/--output", "file",
     "must be a folder, not an existing file"),
    (["optimise", DESIGN, "--cache"], "--cache", "file/cache",
     "must lie in a folder, but '{}' is a file"),
    (["budget", DESIGN, "--netlist"], "--netlist", "chain.docx",
     "must end in a SPICE netlist extension"),
    (["study", DESIGN, "width", "-o"], "-o/--output", "w.docx",
     "must end in a figure format"),
    (["geometry", DESIGN, "-o"], "-o/--output", "read_only/g.png",
     "must be in a folder you can write"),
]


@pytest.mark.parametrize(("argv", "option", "where", "fault"), CASES,
                         ids=[f"{c[0][0]} {c[1]} {c[2]}" for c in CASES])
def test_a_bad_output_path_is_one_line_before_any_work(argv, option, where, fault, places,
                                                       never_run, capsys):
    places, read_only = places
    if where.startswith("read_only") and not read_only:
        pytest.skip("root without chattr +i: no read-only folder to refuse")
    path = places / where
    blocker = places / where.split("/")[0]
    assert main([*argv, str(path)]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith(f"wptskin: error: {option}: `")
    assert fault.format(blocker) in lines[0]
    assert lines[0].endswith(f"got {str(path)!r}.") or f"(got {str(path)!r})" in lines[0]
    assert sorted(p.name for p in places.iterdir()) == ["file", "folder", "read_only"]


def test_every_output_option_of_the_parser_is_checked():
    """A command's file or folder option missing from OUTPUTS would go unchecked."""
    top = wptskin.cli.parser.parser()
    commands = next(a for a in top._actions if isinstance(a, argparse._SubParsersAction))
    writers = {"--output", "--spice", "--touchstone", "--netlist", "--checkpoint", "--cache"}
    for name, sub in commands.choices.items():
        given = {o for a in sub._actions for o in a.option_strings
                 if o in writers and isinstance(a, argparse._StoreAction)}  # not flags
        if name == "report":  # checked by write_design_report itself, before it builds
            continue
        checked = {option.split("/")[-1] for _, option, _ in OUTPUTS.get(name, ())}
        assert given == checked, name


def test_a_read_only_place_is_refused_for_root_too(tmp_path, make_read_only):
    """As root os.access answers for an immutable folder (chattr +i binds root too)."""
    import subprocess
    import sys

    place = tmp_path / "mounted"
    place.mkdir()
    if not make_read_only(place):
        pytest.skip("root without chattr +i: no read-only place to try")
    for argv, option, must in (
            (["link", DESIGN, "--spice", str(place / "x.cir")], "--spice",
             "`path` must be in a folder"),
            (["ingest", TOUCHSTONE, "-o", str(place / "out")], "-o/--output",
             "`directory` must be a folder")):
        done = subprocess.run([sys.executable, "-m", "wptskin.cli", *argv],
                              capture_output=True, text=True)
        assert done.returncode == 1 and done.stdout == ""
        assert done.stderr == (f"wptskin: error: {option}: {must} you can write; "
                               f"{str(place)!r} is not writable (got {argv[-1]!r}).\n")
    assert list(place.iterdir()) == []


def test_a_spice_file_without_an_extension_gets_cir_and_says_so(tmp_path, capsys):
    out = tmp_path / "coils"
    assert main(["link", DESIGN, "--spice", str(out)]) == 0
    captured = capsys.readouterr()
    written = tmp_path / "coils.cir"
    assert captured.err.splitlines() == [
        f"wptskin: warning: {str(out)!r} has no extension: writing CIR to {str(written)!r}."]
    assert captured.out.splitlines()[-1] == f"wrote {written}"
    assert ".SUBCKT" in written.read_text().upper()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["coils.cir"]


def test_the_sweeps_default_output_and_a_bare_name_are_checked(tmp_path, monkeypatch, capsys,
                                                              never_run):
    monkeypatch.chdir(tmp_path)
    Path("reports").write_text("not a folder")  # where the default output would go
    assert main(["sweep", SWEEP]) == 1
    assert capsys.readouterr().err == (
        "wptskin: error: -o/--output: `path` must lie in a folder, but 'reports' is a file; "
        "got 'reports/width_distance.nc'.\n")
    args = argparse.Namespace(command="sweep", sweep=SWEEP, output="result", checkpoint=None)
    with pytest.warns(UserWarning, match="'result' has no extension: writing NC to 'result.nc'"):
        check_outputs(args)
    assert args.output == Path("result.nc")


def test_an_os_error_during_the_work_is_one_line(monkeypatch, capsys, tmp_path):
    target = tmp_path / "x.nc"

    def fails(args):
        raise PermissionError(13, "Permission denied", str(target))

    monkeypatch.setattr(wptskin.cli.parser, "run_check", fails)
    assert main(["check", DESIGN]) == 1
    assert capsys.readouterr().err == f"wptskin: error: {str(target)!r}: Permission denied\n"
    with pytest.raises(PermissionError):
        main(["--debug", "check", DESIGN])


def test_ctrl_c_is_one_line_and_exit_130(monkeypatch, capsys):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(wptskin.cli.parser, "run_check", interrupted)
    assert main(["check", DESIGN]) == 130
    assert capsys.readouterr().err == "wptskin: interrupted\n"
