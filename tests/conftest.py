"""Suite-wide set-up."""

import os

import pytest

# The compile notice goes to stderr on a pipe too; tests that compare a command's stderr (in
# this process or in a subprocess, which inherits the environment) must not depend on whether
# an earlier test already compiled a kernel, as in a cold suite.
# tests/test_compile_notice.py turns it back on for itself.
os.environ["GEARPAIR_COMPILE_NOTICE"] = "0"


@pytest.fixture(autouse=True, scope="session")
def _no_compile_notice():
    from gearpair._kernels import _jit

    _jit.NOTICE[0] = False
    yield
