"""The compile notice on a pipe: what is compiled, a heartbeat, the elapsed time when done.

Driven by hand-made compile events (a real cold compile depends on the numba cache and the
machine's speed); the notice's thread checks every 0.25 s, so 1.2 s of "compiling" with the
notice due after 0.1 s and a heartbeat every 0.3 s leaves it several chances to speak.
"""

import time
from types import SimpleNamespace

from gearpair._kernels import _jit


def _event(name, module="gearpair._kernels.propagator"):
    func = SimpleNamespace(__name__=name, __module__=module)
    return SimpleNamespace(data={"dispatcher": SimpleNamespace(py_func=func)})


def test_notice_names_the_kernel_beats_and_says_when_done(capsys, monkeypatch):
    monkeypatch.setattr(_jit, "NOTICE", [True])
    monkeypatch.setattr(_jit, "_NOTICE_AFTER", 0.1)
    monkeypatch.setattr(_jit, "_HEARTBEAT", 0.3)
    notice = _jit._CompileNotice()
    notice.on_start(_event("propagate_tables"))
    notice.on_start(_event("impl", "numba.np.arrayobj"))  # a callee (numba's own: not named), compiled inside its caller's compilation
    time.sleep(1.2)
    notice.on_end(_event("impl", "numba.np.arrayobj"))
    notice.on_end(_event("propagate_tables"))
    lines = capsys.readouterr().err.splitlines()  # stderr is not a terminal here: whole lines
    assert lines[0].startswith("gearpair: compiling propagate_tables with numba, once per machine"), lines
    assert any("2 functions so far (now propagate_tables)" in line for line in lines[1:-1]), lines
    assert lines[-1].startswith("gearpair: compiled propagate_tables (2 functions) in 1."), lines


def test_a_quick_compile_says_nothing(capsys, monkeypatch):
    # Loading from the cache or compiling a small helper: under _NOTICE_AFTER, no line at all.
    monkeypatch.setattr(_jit, "NOTICE", [True])
    notice = _jit._CompileNotice()
    notice.on_start(_event("region_of"))
    notice.on_end(_event("region_of"))
    time.sleep(0.3)
    assert capsys.readouterr().err == ""
