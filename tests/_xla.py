"""XLA flags for the test processes (set by conftest.py before jax starts; passed on to the subprocesses).

The tests compile dozens of tiny programs whose run time is milliseconds: LLVM's optimisation passes are
most of their compile time, so the tests compile at XLA's backend optimisation level 0 (measured on the
tiny ASP program, AMD EPYC, 2 cores: its init 55.6 s -> 4.4 s, its chunk 40.7 s -> 20.1 s). The program's
operations and their semantics are the same; float results may differ in the last bit (instruction
selection), and every comparison in the suite is between programs compiled the same way. At that level
``train.cpu_fusion_emitters: auto`` also leaves XLA's CPU fusion emitters off (``train.compiler_options``):
the tiny ASP chunk then compiles in ~30 s instead of ~48 s (2 loaded cores), and the ten curriculum-variant
tests of test_train.py take 888 s instead of 1,061 s (same load, load average ~4.7).
"""

TEST_XLA_FLAGS = "--xla_backend_optimization_level=0"


def cpu_model() -> str:
    """The CPU's model name and a digest of its feature flags: XLA compiles for the host's features, so a
    compiled program's float results are reproducible where both agree."""
    import hashlib

    try:
        info = open("/proc/cpuinfo").read().splitlines()
        model = next(ln.split(":", 1)[1].strip() for ln in info if ln.startswith("model name"))
        flags = next(ln.split(":", 1)[1].split() for ln in info if ln.startswith("flags"))
        return f"{model} [flags {hashlib.sha1(' '.join(sorted(flags)).encode()).hexdigest()[:12]}]"
    except (OSError, StopIteration):
        import platform

        return platform.processor()
