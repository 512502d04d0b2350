"""A real single-node Slurm of its own, for the tests: Debian's munged, slurmctld and slurmd
started on a private configuration under a temporary folder (its own ports, spool, state,
logs and generated munge key; no accounting, no cgroups), and stopped at the end whatever
happens.

    with PrivateSlurm(folder) as slurm:
        subprocess.run(["sbatch", ...], env=slurm.env)

The daemons run in the foreground as children of this process, each told by the kernel to
end when this process does (PR_SET_PDEATHSIG), so a test killed outright leaves no daemon
behind. `python3 tests/slurm/private_slurm.py` starts one by hand and waits for Ctrl-C.
"""

import ctypes
import getpass
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

DAEMONS = {"munged": "/usr/sbin/munged", "slurmctld": "/usr/sbin/slurmctld", "slurmd": "/usr/sbin/slurmd"}


def _die_with_parent():
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def _free_ports(n):
    sockets = [socket.socket() for _ in range(n)]
    for s in sockets:
        s.bind(("127.0.0.1", 0))
    ports = [s.getsockname()[1] for s in sockets]
    for s in sockets:
        s.close()
    return ports


class SlurmError(RuntimeError):
    pass


class PrivateSlurm:
    def __init__(self, folder, cpus=2, max_array_size=1001):
        self.folder = Path(folder)
        self.cpus = cpus
        self.max_array_size = max_array_size
        self.processes = {}
        self.env = dict(os.environ)

    def log(self, name):
        path = self.folder / "log" / f"{name}.log"
        return path.read_text(errors="replace") if path.exists() else f"(no {path})"

    def _fail(self, what):
        logs = "\n".join(f"--- {n}.log\n{self.log(n)[-3000:]}" for n in ("munged", "slurmctld", "slurmd"))
        raise SlurmError(f"{what}\n{logs}")

    def __enter__(self):
        missing = [path for path in DAEMONS.values() if not os.access(path, os.X_OK)]
        missing += [c for c in ("sbatch", "squeue", "scontrol", "scancel", "sinfo") if shutil.which(c) is None]
        if missing:
            raise SlurmError("not installed: " + ", ".join(missing) +
                             " (Debian's slurm-wlm and munge; tools/setup installs them)")
        try:
            self._start()
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc):
        self.stop()
        return False

    def _spawn(self, name, args):
        log = open(self.folder / "log" / f"{name}.out", "wb")
        self.processes[name] = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT,
                                                preexec_fn=_die_with_parent, env=self.env)
        log.close()

    def _start(self):
        f = self.folder
        for sub in ("munge", "state", "spool", "log"):
            (f / sub).mkdir(parents=True, exist_ok=True)
        (f / "munge").chmod(0o700)
        key = f / "munge" / "munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        sock = f / "munge" / "munge.sock"
        self._spawn("munged", [DAEMONS["munged"], "--foreground", "--force", f"--socket={sock}",
                               f"--key-file={key}", f"--log-file={f}/log/munged.log",
                               f"--pid-file={f}/munge/munged.pid", f"--seed-file={f}/munge/seed"])
        self._wait(lambda: sock.exists(), 10, "munged made no socket")
        user = getpass.getuser()
        ctld_port, slurmd_port = _free_ports(2)
        conf = f / "slurm.conf"
        conf.write_text(f"""# A private single-node cluster for gaitlab's tests (tests/slurm/private_slurm.py).
ClusterName=gaitlabtest
SlurmctldHost=localhost
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
SlurmUser={user}
SlurmdUser={user}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={sock}
StateSaveLocation={f}/state
SlurmdSpoolDir={f}/spool
SlurmctldPidFile={f}/slurmctld.pid
SlurmdPidFile={f}/slurmd.pid
SlurmctldLogFile={f}/log/slurmctld.log
SlurmdLogFile={f}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MaxArraySize={self.max_array_size}
ReturnToService=2
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs={self.cpus} State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
""")
        self.env["SLURM_CONF"] = str(conf)
        self._spawn("slurmctld", [DAEMONS["slurmctld"], "-D", "-i", "-f", str(conf)])
        self._spawn("slurmd", [DAEMONS["slurmd"], "-D", "-N", "localhost", "-f", str(conf)])
        self._wait(self._node_idle, 60, "the node did not come up idle")

    def _node_idle(self):
        for name, p in self.processes.items():
            if p.poll() is not None:
                self._fail(f"{name} exited with {p.returncode}")
        r = subprocess.run(["sinfo", "--noheader", "--format=%t"], env=self.env,
                           capture_output=True, text=True)
        return r.returncode == 0 and r.stdout.strip() == "idle"

    def _wait(self, ready, seconds, what):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if ready():
                return
            time.sleep(0.2)
        self._fail(f"{what} within {seconds} s")

    def queue(self):
        """squeue's lines: "JOBID_TASK STATE", one per job or array task."""
        r = subprocess.run(["squeue", "--noheader", "--array", "--format=%i %t"], env=self.env,
                           capture_output=True, text=True, check=True)
        return [line.split() for line in r.stdout.splitlines() if line.strip()]

    def wait_until_empty(self, seconds):
        self._wait(lambda: not self.queue(), seconds, "the queue did not empty")

    def stop(self):
        if "slurmctld" in self.processes and self.processes["slurmctld"].poll() is None:
            subprocess.run(["scancel", "--full", "--user", getpass.getuser()], env=self.env,
                           capture_output=True)
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline:
                try:
                    if not self.queue():
                        break
                except subprocess.CalledProcessError:
                    break
                time.sleep(0.2)
        # slurmd first: it ends its jobs' step daemons; then the controller; then munge.
        for name in ("slurmd", "slurmctld", "munged"):
            p = self.processes.pop(name, None)
            if p is None:
                continue
            if p.poll() is None:
                p.terminate()
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


if __name__ == "__main__":
    import tempfile

    signal.signal(signal.SIGTERM, signal.default_int_handler)  # cleaned up as for Ctrl-C
    with tempfile.TemporaryDirectory(prefix="gaitlab_slurm_") as folder:
        with PrivateSlurm(folder) as cluster:
            print(f"export SLURM_CONF={cluster.env['SLURM_CONF']}", flush=True)
            try:
                signal.pause()
            except KeyboardInterrupt:
                pass
    sys.exit(0)
