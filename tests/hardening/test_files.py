"""What a path points at (issue 20, items 1 and 9): only regular files are read, never more bytes
than the limit (whatever their size says), and a file a spec names must declare itself a neurodsl
document — else it is refused without a word of it quoted."""

import os
import threading

import pytest
from conftest import MARKIN

from neurodsl.core.errors import SpecError
from neurodsl.core.files import read_regular
from neurodsl.core.yamlio import load_yaml

SECRET = "root:$6$SECRETHASH:19000:0:99999:7:::\ndaemon:*:19000:0:99999:7:::\n"


def _in_time(fn, seconds=10.0):
    """``fn()`` in a thread; fails if it blocks (a FIFO opened for reading waits for a writer)."""
    out = {}

    def call():
        try:
            out["value"] = fn()
        except BaseException as e:  # noqa: BLE001
            out["error"] = e

    t = threading.Thread(target=call, daemon=True)
    t.start()
    t.join(seconds)
    assert not t.is_alive(), "the read blocked"
    return out


@pytest.fixture
def paths(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    link = tmp_path / "link"
    os.symlink("/dev/zero", link)
    secret = tmp_path / "shadow"
    secret.write_text(SECRET)
    return {"fifo": fifo, "link": link, "secret": secret, "zero": "/dev/zero", "urandom": "/dev/urandom"}


@pytest.mark.parametrize("name", ["zero", "urandom", "fifo", "link"])
def test_devices_and_fifos_are_refused_at_once(paths, name):
    got = _in_time(lambda: load_yaml(paths[name]))
    assert isinstance(got.get("error"), SpecError)
    msg = got["error"].diagnostics[0].message
    assert ("a device" in msg or "a FIFO" in msg) and "not read" in msg


def test_the_limit_counts_bytes_read_not_the_size_stat_reports(monkeypatch):
    """/proc files report size 0; the limit holds all the same."""
    assert os.stat("/proc/self/maps").st_size == 0
    with pytest.raises(SpecError, match="larger than the 100 bytes"):
        read_regular("/proc/self/maps", 100)
    import neurodsl.core.yamlio as y

    monkeypatch.setattr(y, "MAX_BYTES", 64)
    with pytest.raises(SpecError, match="larger than"):
        load_yaml("/proc/self/maps")


def _cli(argv, capsys):
    from neurodsl.cli import main

    try:
        main([str(a) for a in argv])
        code = 0
    except SystemExit as e:
        code = e.code
    out = capsys.readouterr()
    return code, out.out + out.err


@pytest.mark.parametrize("name", ["zero", "urandom", "fifo", "link", "secret"])
@pytest.mark.parametrize(
    "field",
    ["include", "initial", "tune-network", "variables", "state-network", "study-values"],
)
def test_a_path_in_a_spec_is_followed_only_to_a_neurodsl_file(tmp_path, paths, name, field, capsys):
    target = paths[name]
    spec = tmp_path / "spec.yaml"
    texts = {
        "include": f"neurodsl: 1\ninclude: ['{target}']\n",
        "initial": f"neurodsl: 1\ninclude: ['{MARKIN}']\ninitial: {{file: '{target}'}}\n",
        "tune-network": f"neurodsl_tune: 1\nnetwork: '{target}'\nparameters: {{d: [1, 2]}}\n"
        "task: {name: network, duration: 1 s}\nfitness: {period: {population: RG-F, target: 0.8 s}}\n",
        "state-network": f"state:\n  RG-F: {{V: -50}}\nnetwork: '{target}'\n",
        "study-values": f"neurodsl_study: 1\nname: x\ntopologies:\n  a: {{network: '{MARKIN}', "
        f"values: '{target}'}}\n",
    }
    if field == "variables":
        argv = ["simulate", MARKIN, "--duration", "0.1", "--variables", target, "--out", tmp_path / "o"]
    else:
        spec.write_text(texts[field])
        argv = ["validate", spec]
    got = _in_time(lambda: _cli(argv, capsys), 60)
    assert "error" not in got, got.get("error")
    code, text = got["value"]
    assert code == 2, text
    assert "Traceback" not in text
    assert "SECRETHASH" not in text and "daemon" not in text and "root:" not in text, text
    assert "not read" in text, text
    if field != "variables":
        assert text.startswith(f"{spec}:"), text  # located where the path is written


def test_a_command_given_a_foreign_file_does_not_quote_it(paths, tmp_path, capsys):
    for argv in (
        ["simulate", paths["secret"], "--out", tmp_path / "o"],
        ["validate", paths["secret"]],
        ["validate", "--kind", "tuning", paths["secret"]],
        ["validate", "--kind", "state", paths["secret"]],
        ["info", paths["secret"]],
    ):
        code, text = _cli(argv, capsys)
        assert code == 2 and "SECRETHASH" not in text and "daemon" not in text, text


def test_a_part_that_declares_itself_is_still_read(tmp_path, capsys):
    part = tmp_path / "part.yaml"
    part.write_text("# a part\nsynapses:\n  - RG-F -> RG-E: 0.1\n")
    spec = tmp_path / "net.yaml"
    spec.write_text(f"neurodsl: 1\ninclude: ['{MARKIN}', part.yaml]\n")
    code, text = _cli(["validate", spec], capsys)
    assert code == 0, text
