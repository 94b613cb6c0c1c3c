"""Decks that passed the keyword table but broke the code (issue 14, item 4), one test each.

Every one must now be a one-line :class:`DeckError` naming file, line and keyword, caught
by ``sphinxpy check`` as well as by ``sphinxpy run``: int keywords beyond 32 bits, unit
powers that overflow, output intervals that would write millions of files, a domain with
upper <= lower, hostile includes (depth, bombs, FIFOs, devices, directories, size, bytes
that are not UTF-8), line numbers after form feeds and line separators, a byte-order mark,
control characters, denormal numbers, and text that took the reader quadratic time (a
statement of many pairs, a long chain of continuations).  A regression that would hang
fails after :data:`DEADLINE` seconds instead.
"""

import contextlib
import os
import signal

import pytest

from sphinxpy.cli.commands import main
from sphinxpy.deck import DeckError, parse_deck_text, read_deck
from sphinxpy.deck.syntax import MAX_BYTES, MAX_FILES, MAX_INCLUDE_DEPTH
from sphinxpy.deck.validate import EVENT_LIMITS

DEADLINE = 10.0     # s for a test that reads a hostile file

SOD = """\
title    Sod
geometry 1d
time     stop = 0.2
resolution dx = 0.0025
material gas  eos = ideal-gas
body box  material = gas  lower = -1.0  upper = 0.0  density = 1.0    pressure = 1.0
body box  material = gas  lower =  0.0  upper = 1.0  density = 0.125  pressure = 0.1
output   every = 0.05
"""
SOD_LINES = SOD.count("\n")


def parse(text, overrides=()):
    """Parse deck text under the file name ``t.deck``."""
    return parse_deck_text(text, "t.deck", overrides=overrides)


def expect_error(text, line, keyword, *fragments, file="t.deck", overrides=()):
    """Assert parsing fails with a one-line DeckError at ``file:line`` naming ``keyword``."""
    with pytest.raises(DeckError) as info:
        parse(text, overrides)
    return check_error(info.value, file, line, keyword, *fragments)


def check_error(error, file, line, keyword, *fragments):
    """Assert a DeckError is one line, at ``file:line``, about ``keyword``."""
    message = str(error)
    assert (error.file, error.line, error.keyword) == (file, line, keyword), \
        f"error at {error.file}:{error.line} about {error.keyword!r}, want " \
        f"{file}:{line} about {keyword!r}: {message}"
    assert message.startswith(f"{file}:{line}: ") and message.isprintable(), message
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"
    return error


@contextlib.contextmanager
def deadline(seconds=DEADLINE):
    """Fail (rather than hang) a block still running after ``seconds``."""
    def alarm(signum, frame):
        raise AssertionError(f"still running after {seconds} s (the reader blocks)")
    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def read_error(path, file, line, keyword, *fragments):
    """Assert reading the deck file ``path`` fails at ``file:line`` naming ``keyword``."""
    with deadline(), pytest.raises(DeckError) as info:
        read_deck(path)
    return check_error(info.value, str(file), line, keyword, *fragments)


def including(tmp_path, name):
    """Write ``main.deck``: the Sod deck with ``include name`` as its last line."""
    deck = tmp_path / "main.deck"
    deck.write_text(SOD + f"include {name}\n")
    return deck


# ---------------------------------------------------------------- numbers and units

@pytest.mark.parametrize("value", ["3e9", "2147483648", "1e300", "-2147483649"])
def test_int_keyword_beyond_32_bits(value):
    expect_error(SOD + f"artificial_stress epsilon = 0.3  n = {value}\n", SOD_LINES + 1,
                 "n", "does not fit the core's 32-bit integers",
                 "[-2147483648, 2147483647]")


def test_int_keyword_at_32_bits_is_accepted():
    deck = parse(SOD.replace("stop = 0.2", "stop = 0.2  max_steps = 2147483647")
                 + "artificial_stress n = 2147483647\n")
    assert deck.section("artificial_stress")["n"] == 2 ** 31 - 1
    assert deck.section("time")["max_steps"] == 2 ** 31 - 1


@pytest.mark.parametrize("unit, fragment", [
    ("m^400", "power 400 of 'm'"),
    ("1/m^-12", "power -12 of 'm'"),
    ("m^" + "9" * 5000, "out of range"),
    ("m" + "9" * 30, "out of range"),
    ("km^9*km^9*km^9*km^9*km^9*km^9*km^9", "beyond what a float holds"),
])
def test_unit_powers_that_overflow(unit, fragment):
    expect_error(SOD.replace("dx = 0.0025", f"dx = 1 {unit}"), 4, "dx", fragment)


def test_unit_factors_are_exact():
    """Factors are exact rationals rounded once: km^63 / km^62 is km, km/s is 0.1 cm/us."""
    from sphinxpy.units import parse_unit
    assert parse_unit("km^9*km^9*km^9*km^9*km^9*km^9*km^9/km^9/km^9/km^9/km^9/km^9/km^9/km^8"
                      ).factor_to_internal == 1e5
    assert parse_unit("km/s").factor_to_internal == 0.1
    assert parse_unit("MPa").factor_to_internal == 1e-5


@pytest.mark.parametrize("value", ["1e-320", "5e-324", "1e-400", "0." + "0" * 400 + "1",
                                   "1e-307 ns"])
def test_numbers_below_the_smallest_normal_float(value):
    expect_error(SOD.replace("stop = 0.2", f"stop = {value}"), 3, "stop",
                 "number too small")


def test_zero_stays_zero():
    deck = parse(SOD.replace("pressure = 0.1", "pressure = 0.0e-400"))
    assert deck.bodies[1]["pressure"] == 0.0


# ---------------------------------------------------------------- event intervals

@pytest.mark.parametrize("keyword", sorted(EVENT_LIMITS))
@pytest.mark.parametrize("value", ["1e-300", "1e-10"])
def test_interval_that_would_write_millions_of_files(keyword, value):
    given = f"{keyword} = {value}" if keyword == "every" else \
        f"every = 0.05  {keyword} = {value}"
    text = SOD.replace("every = 0.05", given)
    limit, events = EVENT_LIMITS[keyword]
    expect_error(text, SOD_LINES, keyword, f"'{keyword}' = {float(value):g} us would write",
                 f"{events} up to stop = 0.2 us (at most {limit})")


@pytest.mark.parametrize("keyword", sorted(EVENT_LIMITS))
def test_interval_at_its_limit_is_accepted(keyword):
    every = 0.2 / EVENT_LIMITS[keyword][0]
    deck = parse(SOD, [f"output.{keyword}={every!r}"])
    assert deck.section("output")[keyword] == every


def test_interval_from_the_command_line_is_blamed_on_it():
    expect_error(SOD, 2, "restart_every", "checkpoints up to stop = 0.2 us",
                 file="<command line>", overrides=["time.cfl=0.2", "output.restart_every=1e-9"])


def test_check_command_refuses_the_interval(tmp_path, capsys):
    deck = tmp_path / "tiny.deck"
    deck.write_text(SOD.replace("every = 0.05", "every = 0.05  tracer_every = 1e-300"))
    assert main(["check", str(deck)]) == 2
    err = capsys.readouterr().err
    assert err == (f"sphinxpy: error: {deck}:{SOD_LINES}: output: 'tracer_every' = 1e-300 "
                   "us would write 2e+299 tracer records up to stop = 0.2 us (at most "
                   "1000000); give a larger 'tracer_every'\n"), err


# ---------------------------------------------------------------- domain

@pytest.mark.parametrize("lower, upper", [("1", "-1"), ("0", "0")])
def test_domain_upper_must_exceed_lower(lower, upper):
    expect_error(SOD + f"domain lower = {lower}  upper = {upper}\n", SOD_LINES + 1, "upper",
                 "'upper' must exceed 'lower'")


# ---------------------------------------------------------------- includes

def test_include_nested_too_deep(tmp_path):
    for level in range(600):
        (tmp_path / f"d{level}.inc").write_text(f"$ level {level}\ninclude d{level + 1}.inc\n")
    (tmp_path / "d600.inc").write_text("$ bottom\n")
    error = read_error(including(tmp_path, "d0.inc"), tmp_path / f"d{MAX_INCLUDE_DEPTH - 2}.inc",
                       2, f"d{MAX_INCLUDE_DEPTH - 1}.inc", f"at most {MAX_INCLUDE_DEPTH}")
    assert "nested" in str(error)


def test_include_bomb_stops_early(tmp_path):
    for level in range(20):        # 2^20 inclusions of a few bytes, 20 deep
        (tmp_path / f"b{level}.inc").write_text(f"include b{level + 1}.inc\n" * 2)
    (tmp_path / "b20.inc").write_text("$ bottom\n")
    with pytest.raises(DeckError) as info, deadline():
        read_deck(including(tmp_path, "b0.inc"))
    assert f"more than {MAX_FILES} files read" in str(info.value), str(info.value)
    assert info.value.file.endswith(".inc") and info.value.line in (1, 2), str(info.value)


def test_include_fifo_does_not_block(tmp_path):
    os.mkfifo(tmp_path / "pipe.inc")
    read_error(including(tmp_path, "pipe.inc"), tmp_path / "main.deck", SOD_LINES + 1,
               str(tmp_path / "pipe.inc"), "it is a FIFO, not a deck file")


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_include_device_is_refused(tmp_path, device):
    read_error(including(tmp_path, device), tmp_path / "main.deck", SOD_LINES + 1, device,
               "it is a character device")


def test_include_directory_is_refused(tmp_path):
    (tmp_path / "sub").mkdir()
    read_error(including(tmp_path, "sub"), tmp_path / "main.deck", SOD_LINES + 1,
               str(tmp_path / "sub"), "it is a directory")


def test_deck_that_is_a_fifo_is_refused(tmp_path):
    os.mkfifo(tmp_path / "pipe.deck")
    read_error(tmp_path / "pipe.deck", tmp_path / "pipe.deck", 0, str(tmp_path / "pipe.deck"),
               "it is a FIFO")


def test_include_larger_than_the_limit(tmp_path):
    with open(tmp_path / "big.inc", "wb") as big:       # sparse: no disk used
        big.truncate(2 ** 30)
    read_error(including(tmp_path, "big.inc"), tmp_path / "main.deck", SOD_LINES + 1,
               str(tmp_path / "big.inc"), f"longer than {MAX_BYTES} bytes")


def test_include_not_utf8_names_its_own_line(tmp_path):
    (tmp_path / "latin1.inc").write_bytes("$ ok\n$ d\xe9j\xe0 vu\n".encode("latin-1"))
    read_error(including(tmp_path, "latin1.inc"), tmp_path / "latin1.inc", 2, "0xe9",
               "not UTF-8 text: byte 0xe9")


# ---------------------------------------------------------------- characters and lines

@pytest.mark.parametrize("separator", ["\x0c", "\x0b", "\x1c", "\x1d", "\x1e", "\x85",
                                       "\u2028", "\u2029"])
def test_line_numbers_after_characters_that_splitlines_breaks_at(separator):
    text = SOD.replace("title    Sod", "title    Sod " + separator + " tube").replace(
        "stop = 0.2", "stop = 0.2  cfll = 0.3")
    allowed = separator in "\x0c\x0b\u2028\u2029"   # whitespace; the others are refused
    if allowed:
        expect_error(text, 3, "cfll", "unknown keyword 'cfll'")
    else:
        expect_error(text, 1, f"U+{ord(separator):04X}", "control character")


def test_form_feed_line_between_statements():
    deck = parse(SOD.replace("geometry 1d\n", "geometry 1d\n\x0c\n"))
    assert deck.bodies[0].line == 7, deck.bodies[0].line


@pytest.mark.parametrize("ending", ["\r\n", "\r"])
def test_windows_and_old_mac_line_endings(ending):
    text = SOD.replace("\n", ending).replace("stop = 0.2", "stop = -1")
    expect_error(text, 3, "stop", "out of range")


def test_byte_order_mark(tmp_path):
    (tmp_path / "bom.deck").write_bytes(b"\xef\xbb\xbf" + SOD.encode())
    deck = read_deck(tmp_path / "bom.deck")
    assert deck.section("title").label == "Sod"
    assert parse("\ufeff" + SOD).section("title").line == 1


def test_byte_order_mark_inside_a_line_is_shown():
    error = expect_error(SOD.replace("time ", "\ufefftime "), 3, "\ufefftime")
    assert "'\\ufefftime'" in str(error), str(error)


@pytest.mark.parametrize("char", ["\x00", "\x07", "\x1b", "\x7f", "\x9b"])
def test_control_character(char):
    column = SOD.splitlines()[5].index("lower = -1.0") + len("lower = -1.0") + 1
    expect_error(SOD.replace("lower = -1.0", f"lower = -1.0{char}"), 6,
                 f"U+{ord(char):04X}", "control character", f"column {column}")


def test_invisible_characters_are_shown_in_messages():
    error = expect_error(SOD.replace("stop = 0.2", "stop\u200b = 0.2"), 3, "stop\u200b")
    assert "stop\\u200b" in str(error), str(error)


# ---------------------------------------------------------------- size and time

@pytest.mark.parametrize("extra, line, keyword", [
    ("output " + "".join(f"k{i} = 1 " for i in range(90_000)), 0, "k0"),     # 1 statement
    ("material m2\n" + "".join(f" k{i} = 1\n" for i in range(80_000)) + "end", 1, "k0"),
    ("tracer t " + "x &\n" * 250_000 + "position = 0", 0, "x"),              # continuations
])
def test_large_statements_are_read_in_linear_time(extra, line, keyword):
    text = SOD.replace("output   every = 0.05\n", "") + extra + "\n"
    assert len(text.encode()) <= MAX_BYTES
    with deadline():
        expect_error(text, SOD_LINES + line, keyword)


def test_deck_text_larger_than_the_limit():
    expect_error(SOD + "$" * MAX_BYTES + "\n", 0, "t.deck", f"longer than {MAX_BYTES} bytes")
