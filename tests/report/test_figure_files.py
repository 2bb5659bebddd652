from wptskin.report.figure_files import save_figure
from wptskin.report.geometry_figure import geometry_figure


def test_save_is_atomic_and_writes_png(tmp_path, kanada):
    out = save_figure(geometry_figure(kanada), tmp_path / "sub" / "g.png", dpi=60)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in out.parent.iterdir()] == ["g.png"]


def test_a_path_without_extension_gets_png_and_says_so(tmp_path, kanada):
    import pytest

    from wptskin.errors import WptskinWarning

    with pytest.warns(WptskinWarning, match=r"has no extension: writing PNG to '.*g\.png'"):
        out = save_figure(geometry_figure(kanada), tmp_path / "g", dpi=40)
    assert out == tmp_path / "g.png"
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["g.png"]  # no empty file, no leftover


def test_bad_figure_paths_are_refused_before_drawing(tmp_path):
    import pytest

    from wptskin.errors import InputError
    from wptskin.report.figure_files import figure_path

    (tmp_path / "folder").mkdir()
    (tmp_path / "file.txt").write_text("x")
    cases = [("", r"`path` must name a file; got ''"),
             (tmp_path / "folder", r"must name a file, not an existing folder"),
             (tmp_path / "file.txt" / "g.png", r"must lie in a folder, but .*file\.txt"),
             (tmp_path / "g.docx", r"must end in a figure format \(\.eps, .*\.png.*\); got")]
    for path, message in cases:
        with pytest.raises(InputError, match=message):
            figure_path(path)
    assert figure_path(tmp_path / "g.PDF") == tmp_path / "g.PDF"
