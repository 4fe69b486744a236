"""``python -m tmf_sim.demo`` on arguments a user gets wrong: a clear ``error: ...`` naming the
argument or the file and exit status 2, before any simulation, never a traceback.

Before: ``--duration 0`` (or negative) ended in an IndexError in ``Record.pulses``, ``nan`` in
a ValueError of ``math.ceil``, ``--master-step 0`` in a ValueError traceback, an unknown
``--modulator`` in fmpy's "fmi2Terminate failed", ``--out`` naming a file in
FileExistsError, a file that is no FMU in BadZipFile; and an FMU of another layout (cube8)
ran and was reported as "layout ref24", checked against ref24's bounds.
"""

from __future__ import annotations

import zipfile

import pytest
from closed_loop_fixtures import _fmu_or_fail, ref24_fmu  # noqa: F401
from tmf_sim import demo


def _fails(capsys, argv, *expected) -> str:
    assert demo.main(argv) == 2
    message = capsys.readouterr().err
    assert message.startswith("error: "), message
    for text in expected:
        assert text in message, message
    return message


@pytest.mark.parametrize("option,value", [
    ("--duration", "0"), ("--duration", "-5"), ("--duration", "nan"), ("--duration", "inf"),
    ("--master-step", "0"), ("--master-step", "nan"), ("--master-step", "-0.01"),
])
def test_bad_times(ref24_fmu, tmp_path, capsys, option, value):  # noqa: F811
    argv = ["--fmu", str(ref24_fmu), "--out", str(tmp_path / "o"), "--duration", "1"]
    _fails(capsys, argv + [option, value], option)
    assert not (tmp_path / "o").exists()


def test_unknown_modulator_is_an_argparse_error(ref24_fmu, tmp_path, capsys):  # noqa: F811
    with pytest.raises(SystemExit) as exit_info:
        demo.main(["--fmu", str(ref24_fmu), "--out", str(tmp_path), "--modulator", "sine"])
    assert exit_info.value.code == 2
    assert "--modulator" in capsys.readouterr().err


def test_out_naming_a_file(ref24_fmu, tmp_path, capsys):  # noqa: F811
    target = tmp_path / "taken"
    target.write_text("")
    _fails(capsys, ["--fmu", str(ref24_fmu), "--out", str(target), "--duration", "1"],
           "--out", str(target))


def test_unusable_fmu_files(ref24_fmu, tmp_path, capsys):  # noqa: F811
    not_zip = tmp_path / "not.fmu"
    not_zip.write_text("not an FMU")
    _fails(capsys, ["--fmu", str(not_zip), "--out", str(tmp_path / "o")], "--fmu", str(not_zip))
    _fails(capsys, ["--fmu", str(tmp_path), "--out", str(tmp_path / "o")], "--fmu",
           "not a file")
    broken = tmp_path / "broken.fmu"
    with zipfile.ZipFile(ref24_fmu) as original, zipfile.ZipFile(broken, "w") as copy:
        for info in original.infolist():
            data = original.read(info)
            copy.writestr(info, b"\x7fELF broken" if info.filename.endswith(".so") else data)
    _fails(capsys, ["--fmu", str(broken), "--out", str(tmp_path / "o")], str(broken), "binary")
    assert not (tmp_path / "o").exists()


def test_an_fmu_of_another_layout_is_refused(tmp_path, capsys):
    cube8 = _fmu_or_fail("cube8")
    _fails(capsys, ["--fmu", str(cube8), "--out", str(tmp_path / "o"), "--duration", "1"],
           "cube8", "ref24")


def test_the_allocator_table_counts_the_checks_a_short_run_has(ref24_fmu, monkeypatch):  # noqa: F811
    """A run shorter than the 30 s settle time evaluates 4 of the 6 hold checks
    (``hold_verdicts``); the table said "checks passed (of 6)" all the same."""
    monkeypatch.setattr(demo, "ALLOCATORS", ("lp",))
    rows = demo.allocator_table(ref24_fmu, duration=1.0)
    assert rows[0]["checks passed"] <= 4
    header = demo.table_markdown(rows).splitlines()[0]
    assert header.endswith("checks passed (of 4) |"), header


def test_a_missing_fmu_is_built_where_the_user_named_it(ref24_fmu, tmp_path, monkeypatch):  # noqa: F811
    """``ensure_fmu`` / ``build_fmu`` run ``tmf fmu`` in the repository, so a relative
    ``--fmu out/x.fmu`` (and a relative layout file) meant the repository's ``out/``: from any
    other directory (``cd python`` as the campaign's example does) the demo could not build
    its FMU ("directory 'out' does not exist", or the FMU landed in the repository and the
    demo then found no file where it looked). Found by the docs audit."""
    from tmf_sim import build

    layout = tmp_path / "my_line2.json"
    layout.write_text((build.REPO_ROOT / "layouts" / "line2.json").read_text())
    monkeypatch.chdir(tmp_path)
    made = build.build_fmu("my_line2.json", "out/x.fmu", cargo_build=False)
    assert (tmp_path / "out" / "x.fmu").is_file()
    assert made.is_file()
    with zipfile.ZipFile(tmp_path / "out" / "x.fmu") as archive:
        assert '"line2"' in archive.read("resources/layout.json").decode()
