# SPDX-License-Identifier: GPL-3.0-or-later
"""process and measure: one measured process, and the users' path command."""
import os
import sys

import pytest

from delfsbench.config import Config
from delfsbench.measure import folder_bytes, limit_options, users_command
from delfsbench.process import Timeout, last_json, measure


@pytest.fixture
def config(tmp_path):
    return Config(build=str(tmp_path), work=str(tmp_path), bench="delfs-bench", delfs="delfs",
                  cad_time_limit=20.0, cad_max_vertices=1000)


def test_measure_returns_stdout_wall_peak_and_code(config):
    run = measure(config, [sys.executable, "-c", "print('{\"a\": 1}'); b = bytearray(50 * 2**20)"])
    assert last_json(run.out) == {"a": 1}
    assert run.code == 0 and run.wall > 0
    assert run.peak_kib >= 50 * 1024  # the child's own peak, from wait4


def test_an_exit_code_not_asked_for_is_an_error(config):
    cmd = [sys.executable, "-c", "import sys; sys.stderr.write('bad input'); sys.exit(3)"]
    with pytest.raises(RuntimeError, match=r"failed \(exit code 3\): bad input"):
        measure(config, cmd)
    assert measure(config, cmd, ok_codes=(0, 3)).code == 3


def test_a_process_past_its_timeout_is_killed(config):
    with pytest.raises(Timeout):
        measure(config, [sys.executable, "-c", "import time; time.sleep(30)"], timeout=0.2)


class Knows:
    def __init__(self, name, path, words):
        self.name, self.path, self.words = name, path, set(words)

    def knows(self, word):
        return word in self.words


def test_limits_apply_to_cad_parts_as_far_as_a_binary_knows_them(config):
    cad = {"cad": True, "opts": ["--merge-coplanar"]}
    both = Knows("after", "delfs", ["--time-limit", "--max-vertices"])
    assert limit_options(cad, both, config) == (["--time-limit", "20.0", "--max-vertices", "1000"], 150.0)
    assert limit_options(cad, Knows("before", "old", []), config) == ([], 20.0)
    assert limit_options({"opts": []}, both, config) == ([], None)


def test_the_users_command_has_the_row_s_options(config):
    cli = Knows("after", "/b/delfs", ["--time-limit", "--max-vertices"])
    cmd, timeout = users_command({"cad": True, "opts": ["--merge-coplanar"]}, "in.off", cli, "/tmp/o", config)
    assert cmd == ["/b/delfs", "estimate", "in.off", "-o", "/tmp/o", "--merge-coplanar",
                   "--time-limit", "20.0", "--max-vertices", "1000"]
    assert timeout == 150.0


def test_folder_bytes_counts_every_file(tmp_path):
    (tmp_path / "a").write_bytes(b"x" * 10)
    os.mkdir(tmp_path / "sub")
    (tmp_path / "sub" / "b").write_bytes(b"y" * 5)
    assert folder_bytes(str(tmp_path)) == 15
