"""The atomic write under kill -9: a process killed half way through writing a checkpoint
leaves the previous checkpoint as the folder's newest readable one, and a restart reads it."""

import os
import signal
import subprocess
import sys
from pathlib import Path

from sphinxpy.io.restart import latest_restart, read_restart_or_earlier, restart_name

#: A child that writes the checkpoint of step 1, then dies by SIGKILL while writing the one
#: of step 2 (every group written and flushed, the file open, not yet sealed or complete).
CHILD = """
import os, signal, sys
from helpers import simulate, sod_deck
from sphinxpy.io import restart_write
from sphinxpy.io.restart import restart_name, write_restart
folder = sys.argv[1]
sim = simulate(sod_deck(0.01), 0.01)
write_restart(restart_name(folder, 1), sim)
def killed(f):
    f.flush()
    os.kill(os.getpid(), signal.SIGKILL)
restart_write.integrity.seal = killed
write_restart(restart_name(folder, 2), sim)
"""


def test_kill_during_a_write_leaves_the_previous_checkpoint(tmp_path):
    tests = Path(__file__).resolve().parents[1]
    env = dict(os.environ, OMP_NUM_THREADS="1",
               PYTHONPATH=os.pathsep.join([str(tests), os.environ.get("PYTHONPATH", "")]))
    child = subprocess.run([sys.executable, "-c", CHILD, str(tmp_path)], env=env,
                           capture_output=True, text=True, timeout=120)
    assert child.returncode == -signal.SIGKILL, \
        f"the child was not killed mid-write (status {child.returncode}): {child.stderr}"
    names = sorted(p.name for p in tmp_path.iterdir())
    assert not restart_name(tmp_path, 2).exists(), f"a half-written checkpoint is in place: {names}"
    assert any(".tmp-" in n for n in names), f"the write was not under way: {names}"
    assert latest_restart(tmp_path) == restart_name(tmp_path, 1), names
    data, note = read_restart_or_earlier(tmp_path)
    assert data.path == restart_name(tmp_path, 1) and note is None, (data.path, note)
