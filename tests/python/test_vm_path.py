"""The muscle core's path comes from SINEW_VM_PATH through the Python package, which reads it
and passes it to the library as an argument (the C library reads no environment)."""
import sinew


def test_env_path_is_passed_on(arm, monkeypatch):
    names = [name for name, available in sinew.paths() if available]
    with sinew.Data(arm) as d:
        own = d.path
    for name in names:
        monkeypatch.setenv("SINEW_VM_PATH", name)
        with sinew.Data(arm) as d:
            assert d.path == name
    # as before, a name this build or CPU does not run leaves the data's own choice
    monkeypatch.setenv("SINEW_VM_PATH", "no-such-path")
    with sinew.Data(arm) as d:
        assert d.path == own
    monkeypatch.delenv("SINEW_VM_PATH")
    with sinew.Data(arm) as d:
        assert d.path == own
