"""Runs roslaunch (and other ROS processes) as subprocesses on masters of their own, and ends them for sure: the
tests that record a run and then re-run, replay or spread it (test_rviz_replay.py, test_offline_rerun.py,
test_distributed.py)."""
import os
import signal
import socket
import subprocess

# make sanitize runs the package 2-3x slower and sets VCL_TIME_SCALE: the tests' own waits scale by it (1 otherwise).
TIME_SCALE = float(os.environ.get('VCL_TIME_SCALE', '1'))
if not TIME_SCALE >= 1.0:
    raise ValueError('VCL_TIME_SCALE must be a number >= 1, not %r' % os.environ.get('VCL_TIME_SCALE'))


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def start(cmd, log_path, env):
    log = open(log_path, 'wb')
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    log.close()
    return proc


def descendants(pid):
    """The processes below pid (roslaunch starts each node in a process group of its own)."""
    children = {}
    for entry in os.listdir('/proc'):
        if entry.isdigit():
            try:
                with open('/proc/%s/stat' % entry) as f:
                    ppid = int(f.read().rsplit(')', 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(entry))
    found, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.append(child)
            todo.append(child)
    return found


def stop(proc, grace=15.0):
    """SIGINT to the process group (roslaunch shuts its nodes down), then SIGTERM, SIGKILL to the group and to
    whatever below it is left."""
    if proc is None:
        return
    below = descendants(proc.pid)
    for sig, wait in ((signal.SIGINT, grace), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        if proc.poll() is not None:
            break
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        try:
            proc.wait(wait)
        except subprocess.TimeoutExpired:
            pass
    try:  # whatever of the group outlived its leader
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    for pid in below:
        try:
            os.kill(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


def tail(path, n=40):
    try:
        with open(path, errors='replace') as f:
            return ''.join(f.readlines()[-n:])
    except OSError as e:
        return str(e)


def small_config(pkg_dir, path, edit):
    """config/experiment.yaml with `edit(config)` applied, written to `path` (a short run's config)."""
    import yaml
    with open(os.path.join(pkg_dir, 'config', 'experiment.yaml')) as f:
        config = yaml.safe_load(f)
    edit(config)
    with open(path, 'w') as f:
        yaml.safe_dump(config, f)
    return path


def run_launch(args, log, env, timeout, what):
    """roslaunch `args` on a master of its own until it ends by itself (experiment.launch and offline.launch end
    when the report is written); stopped and an AssertionError naming `what` and the log's tail after `timeout` [s].
    Returns the exit code and the wall time [s]."""
    import time
    port = free_port()
    began = time.time()
    proc = start(['roslaunch', '-p', str(port)] + args, log, dict(env, ROS_MASTER_URI='http://localhost:%d' % port))
    try:
        proc.wait(timeout)
    except subprocess.TimeoutExpired:
        stop(proc)
        raise AssertionError('%s did not end within %.0f s; %s:\n%s' % (what, timeout, log, tail(log)))
    finally:
        stop(proc)
    return proc.returncode, time.time() - began
