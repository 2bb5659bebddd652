from wptskin.report.figure_files import save_figure
from wptskin.report.geometry_figure import geometry_figure


def test_save_is_atomic_and_writes_png(tmp_path, kanada):
    out = save_figure(geometry_figure(kanada), tmp_path / "sub" / "g.png", dpi=60)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in out.parent.iterdir()] == ["g.png"]
