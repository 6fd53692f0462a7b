"""A tiny runner for the analysis test scripts (no pytest on a bare Debian):
every callable test_* of a module runs; the exit status counts failures."""
import traceback


def run_tests(namespace: dict) -> int:
    tests = [v for k, v in sorted(namespace.items()) if k.startswith("test_") and callable(v)]
    failed = 0
    for t in tests:
        try:
            t()
            print(f"ok   {t.__name__}")
        except Exception:
            failed += 1
            print(f"FAIL {t.__name__}")
            traceback.print_exc()
    print(f"{len(tests) - failed}/{len(tests)} passed")
    return 1 if failed else 0
