"""The rule LIGGGHTS applies to the seed of every random generator it makes (Park-Miller and
Marsaglia alike): an int, prime, above 10000, with its message."""

from ..errors import DeckError

INT_MAX = 2**31 - 1

# the seeds LIGGGHTS' message proposes
SEED_HINTS = ("15485863, 15485867, 32452843, 32452867, 49979687, 49979693, 67867967, 67867979, "
              "86028121, 86028157")


def is_prime(n):
    if n < 2:
        return False
    if n % 2 == 0:
        return n == 2
    k = 3
    while k * k <= n:
        if n % k == 0:
            return False
        k += 2
    return True


def seed_message(seed):
    return ("Random number generation: It is required that the random seed value is > 10000 and a prime "
            f"number.\nThe random seed used was {seed}\n"
            "  Hint 1: start with 'liggghts -echo both < in.script' to find out which command caused this\n"
            f"  Hint 2: possible valid seeds would be the following numbers:\n          {SEED_HINTS}")


def check_seed(seed, cmd=None):
    """LIGGGHTS checks every generator's seed when it is made: a prime above 10000 (and an int)."""
    if seed > INT_MAX:
        text = f"Seed {seed} is larger than INT_MAX ({INT_MAX})"
    elif seed < 10000 or not is_prime(seed):
        text = seed_message(seed)
    else:
        return seed
    raise cmd.error(text) if cmd is not None else DeckError(text)
