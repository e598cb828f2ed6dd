"""sinew bench: every benchmark named runs (issue 18: `sinew bench spindle arm` ran only the
spindle's); an unknown name is refused before anything runs."""
import subprocess


def bench(sinew_bin, *names):
    return subprocess.run([str(sinew_bin), "bench", *names], capture_output=True, text=True, timeout=300)


def test_several_names_all_run(sinew_bin):
    r = bench(sinew_bin, "spindle", "arm")
    assert r.returncode == 0, r.stderr
    lines = [ln.split()[0] for ln in r.stdout.splitlines()]
    assert "spindle_step_ns" in lines and "arm_step_ns" in lines, r.stdout
    assert "arm3d_sim_s_per_wall_s" in lines, r.stdout  # the imported 3-D arm26
    assert not any(n.startswith(("cat_", "muscle_", "render_")) for n in lines), r.stdout


def test_unknown_name_is_refused(sinew_bin):
    r = bench(sinew_bin, "spindle", "nosuch")
    assert r.returncode == 2
    assert "unknown benchmark 'nosuch'" in r.stderr
    assert r.stdout == ""
