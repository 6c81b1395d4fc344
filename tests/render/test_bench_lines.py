"""What ``fogdesign bench`` prints from its records (no GL: the lines are made from the numbers)."""
from fogcore.render import bench


def _result(march_fog_ms, closed_fog_ms, empty_fog_ms):
    return {"goals": {"frames": {"none": {"ms": 10.0}}, "marches": {"fig7": {
        "fog_size": [128, 128], "steps": 30, "max_err": 0.009, "empty_fog_ms": empty_fog_ms,
        "march": {"ms": 70.0, "fog_ms": march_fog_ms}, "closed": {"ms": 60.0, "fog_ms": closed_fog_ms}}}}}


def _arithmetic_line(result):
    (line,) = [s for s in bench.goals(result) if "fog arithmetic only" in s]
    return line


def test_the_fog_arithmetic_ratio_is_the_two_differences_divided():
    # (20 - 2) / (3.5 - 2) = 12
    assert _arithmetic_line(_result(20.0, 3.5, 2.0)).endswith("18.00 / 1.50 ms = 12.0x")


def test_an_empty_pass_slower_than_the_fog_pass_gives_no_ratio():
    """Measured under load: the pass with f = 1 took 19.60 ms, the fog passes 15.12 and 1.11 ms;
    the line said -4.48 / -18.49 ms = -4476869.0x (a division by the 1e-6 floor)."""
    line = _arithmetic_line(_result(15.12, 1.11, 19.60))
    assert line.endswith("-4.48 / -18.49 ms = not measured (the pass with f = 1 took as long: timing noise; "
                         "run on an idle machine)")
    # only the closed form's pass below the empty one: still no ratio
    assert "= not measured" in _arithmetic_line(_result(15.12, 1.11, 5.0))
