"""The timer keys' arithmetic (core/registry.py): its functions spell the widths out (the
compiled build makes them C arithmetic), so they must agree with the named constants."""

from hypothesis import given
from hypothesis import strategies as st

from conro.core import registry as R

tokens = st.integers(min_value=0, max_value=R.TOKEN_MASK)
slots = st.integers(min_value=0, max_value=R.SLOT_MASK)


@given(tokens, slots)
def test_a_key_is_its_token_shifted_past_the_slot_bits_and_splits_back(token, slot):
    key = R.timer_key(token, slot)
    assert key == token << R.SLOT_BITS | slot
    assert R.key_slot(key) == key & R.SLOT_MASK == slot
    assert R.key_token(key) == key >> R.SLOT_BITS == token


@given(tokens)
def test_the_next_token_counts_up_and_wraps_at_the_token_mask(token):
    assert R.next_token(token) == (token + 1) & R.TOKEN_MASK
    assert R.next_token(R.TOKEN_MASK) == 0


def test_the_widths_are_four_bits_of_slot_and_sixteen_of_token():
    assert (R.SLOT_BITS, R.SLOT_MASK, R.TOKEN_MASK) == (4, 15, 0xFFFF)
    assert R.TICK_KEY == R.timer_key(0, R.SLOT_PROBE)
