"""A newcomer's first hour (issue 30): every bundled world by the name --list-worlds prints,
from the command line and from load_world/run; run(..., out=) writes the CLI's run folder;
one-line argument errors; render's video records; no .lock left behind."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import lfbullet
from lfbullet.cli import main
from lfbullet.system.files import bundled_worlds, world_first_sentence

SHORT = ["--duration", "0.5", "--quiet"]


def _listed(capsys) -> dict[str, str]:
    """--list-worlds as {name: description}, a description's continuation lines (indented)
    joined to it."""
    assert main(["--list-worlds"]) == 0
    listed: dict[str, str] = {}
    for line in capsys.readouterr().out.splitlines():
        if line.startswith(" "):
            name = next(reversed(listed))
            listed[name] = f"{listed[name]} {line.strip()}"
        else:
            listed[line.split()[0]] = line.split(None, 1)[1] if " " in line else ""
    return listed


def test_list_worlds_shows_the_swarm_folder_and_whole_sentences(capsys):
    listed = _listed(capsys)
    assert "swarm/mataric_n5" in listed and "u_trap" in listed
    assert len(listed) == len(bundled_worlds()) >= 39
    for name, text in listed.items():
        assert "- " not in text.replace(" - ", ""), f"{name}: a hyphen joined badly: {text}"
        assert not text.endswith("…"), f"{name}: its description is cut: {text}"
        assert text == world_first_sentence(bundled_worlds()[name]), name
    assert "potential-field" in listed["default"]
    # a long first sentence is shown whole, not cut at a line's width
    assert max(map(len, listed.values())) > 200


def test_the_first_sentence_is_whole_and_ends_at_a_sentence_end(tmp_path):
    world = tmp_path / "w.yaml"
    first = "w: Tutuko et al. 2019 Fig. 3(a) — " + "a long clause, " * 12 + "its end."
    world.write_text(f"# {first} The second sentence is left out.\nname: w\n")
    assert world_first_sentence(world) == first.removeprefix("w: ")


@pytest.mark.parametrize(
    "name", ["swarm/mataric_n5", "mataric_n5", "swarm/mataric_n5.yaml", "worlds/swarm/mataric_n5"]
)
def test_a_swarm_world_runs_by_each_of_its_names(tmp_path, monkeypatch, capsys, name):
    monkeypatch.chdir(tmp_path)
    assert main([name, "--out", "run", *SHORT]) == 0
    assert json.loads(Path("run/results.json").read_text())["world"] == "mataric_n5"
    assert "stopped by duration" in capsys.readouterr().out


def test_a_folder_named_like_a_world_does_not_hide_it(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    Path("u_trap").mkdir()
    assert main(["u_trap", "--out", "run", *SHORT]) == 0
    assert lfbullet.load_world("u_trap").name == "u_trap"
    assert lfbullet.load_world("mataric_n5").name == "mataric_n5"


def test_run_by_bundled_name_writes_the_cli_run_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    world = lfbullet.load_world("swarm/laplacian_k3")
    short = type(world.sim)(**{**world.sim.__dict__, "duration_s": 0.5})
    import dataclasses

    document = lfbullet.run(dataclasses.replace(world, sim=short), out="py")
    assert document["world"] == "laplacian_k3"
    for name in ("results.json", "trajectory.csv", "world.yaml", "topdown.png"):
        assert (Path("py") / name).stat().st_size > 0, name
    assert lfbullet.load_world("py/world.yaml").name == "laplacian_k3"


def test_the_same_wording_whatever_stopped_the_run(tmp_path, capsys):
    assert main(["empty", "--out", str(tmp_path / "a"), *SHORT]) == 0
    line = capsys.readouterr().out.splitlines()[0]
    assert "goal not reached; stopped by duration at 0.5 s sim" in line
    assert main(["mataric_n2", "--out", str(tmp_path / "b"), *SHORT]) == 0
    assert "; stopped by duration at 0.5 s sim" in capsys.readouterr().out


def test_an_ambiguous_or_unknown_name_is_one_line(capsys):
    assert main(["mataric", *SHORT]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "did you mean" in err


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--seed", "x"], "--seed: invalid int value"),
        (["--no-such-option"], "unrecognized arguments"),
        (["render"], "required: run_dir"),
        (["render", "r", "--fps", "z"], "--fps: invalid int value"),
    ],
)
def test_argument_errors_are_one_line_exit_2(capsys, argv, words):
    with pytest.raises(SystemExit) as stop:
        main(argv)
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err and "usage:" not in err, err


def test_help_mentions_render(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "lfbullet render RUN_DIR" in " ".join(capsys.readouterr().out.split())


def test_render_names_a_damaged_results_file(tmp_path, capsys):
    assert main(["empty", "--out", str(tmp_path), *SHORT]) == 0
    capsys.readouterr()
    (tmp_path / "results.json").write_text('{"world": ')
    assert main(["render", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert f"{tmp_path / 'results.json'}: not valid JSON" in err and err.count("\n") == 1


def test_a_second_video_keeps_the_first_ones_record(tmp_path, capsys):
    assert main(["empty", "--out", str(tmp_path), *SHORT]) == 0
    small = ["--size", "64x48", "--fps", "4", "--workers", "1"]
    assert main(["render", str(tmp_path), "--video", str(tmp_path / "a.webm"), *small]) == 0
    assert main(["render", str(tmp_path), "--video", str(tmp_path / "b.webm"), *small]) == 0
    record = json.loads((tmp_path / "video.json").read_text())
    assert record["path"].endswith("b.webm")
    assert [Path(v["path"]).name for v in record["videos"]] == ["a.webm", "b.webm"]
    assert all(v["renderer"] in ("tiny", "egl") for v in record["videos"])


def test_tune_quick_then_the_full_run_are_not_refused(tmp_path, monkeypatch):
    from lfbullet.system.files import DATA_ROOT
    from lfbullet.tuning.session import open_run

    monkeypatch.chdir(tmp_path)
    tuning_file = str(DATA_ROOT / "worlds/tuning/avoidance.yaml")
    _, quick, lock = open_run(tuning_file, None, None, quick=True)
    lock.__exit__(None, None, None)
    (quick / "checkpoint.json").write_text("{}")  # as if the smoke run had run
    _, full, lock = open_run(tuning_file, None, None, quick=False)
    lock.__exit__(None, None, None)
    assert quick != full and full == Path("runs/tune") / full.name
    assert not (quick / ".lock").exists() and not (full / ".lock").exists()


def test_a_finished_run_leaves_no_lock_file_and_a_running_one_still_refuses(tmp_path, capsys):
    import subprocess
    import sys

    from lfbullet.system.run_lock import RunDirLock

    out = tmp_path / "run"
    assert main(["empty", "--out", str(out), *SHORT]) == 0
    assert not (out / ".lock").exists()
    capsys.readouterr()
    # Another process holding the folder (the lock is the directory's own flock): refused.
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys; from pathlib import Path\n"
            "from lfbullet.system.run_lock import RunDirLock\n"
            f"with RunDirLock(Path({str(out)!r})):\n"
            "    print('held', flush=True); sys.stdin.read()",
        ],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout is not None and holder.stdout.readline() == "held\n"
        assert main(["empty", "--out", str(out), *SHORT]) == 2
        err = capsys.readouterr().err
        assert "in use by another lfbullet run" in err and f"pid {holder.pid}" in err
    finally:
        holder.communicate("", timeout=30)
    assert main(["empty", "--out", str(out), *SHORT]) == 0
    assert not (out / ".lock").exists()
    # A .lock an older version left is removed once nobody holds it.
    (out / ".lock").write_text("12345\n")
    with RunDirLock(out):
        pass
    assert not (out / ".lock").exists()
