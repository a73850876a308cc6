"""The PRM's rules for the number of neighbours k, in one table: formula, text and labels.

Each rule of the P1/P2 study (the spec's five, plus the k-PRM* rule of Karaman and Frazzoli,
2011) is a ``KRule``: its name (as the command line, the studies and their JSON write it), its
formula, its description, its plot label and its TeX label and macro key. ``resolve_k`` turns a
rule, or a plain number, into k.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from twoD import checks
from twoD.checks import positive_int


@dataclass(frozen=True)
class KRule:
    """One rule for k as a function of the number of milestones n and the dimension d.

    Attributes
    ----------
    name : str
        The rule as written on the command line and in the studies' JSON ("10logn").
    formula : callable
        ``formula(n, d)``: k before rounding, a real; ``k(n, d)`` rounds it up.
    doc : str
        Plain-text description, with the rounding ("k = ceil(10 ln n)").
    label : str
        Label of the rule in the figures (unicode).
    tex : str
        Label of the rule in the writeup (LaTeX).
    key : str
        The rule's part of the writeup's macro names (letters and digits only).
    spec : bool
        Whether the spec's P1/P2 study names the rule (k-PRM* is an addition).
    """

    name: str
    formula: Callable[[int, int], float]
    doc: str
    label: str
    tex: str
    key: str
    spec: bool = True

    def k(self, n: int, dof: int) -> int:
        """k for ``n`` milestones in dimension ``dof``: the formula rounded up, at least 1."""
        return max(1, math.ceil(self.formula(n, dof)))


# Logarithms are natural; every rule rounds up (ceil), so k >= 1.
K_RULE_TABLE: tuple[KRule, ...] = (
    KRule("5", lambda n, d: 5, "k = 5", "k = 5", r"$k=5$", "k5"),
    KRule("10", lambda n, d: 10, "k = 10", "k = 10", r"$k=10$", "k10"),
    KRule(
        "logn",
        lambda n, d: math.log(n),
        "k = ceil(ln n)",
        "k = ⌈ln n⌉",
        r"$k=\lceil\ln n\rceil$",
        "logn",
    ),
    KRule(
        "10logn",
        lambda n, d: 10 * math.log(n),
        "k = ceil(10 ln n)",
        "k = ⌈10 ln n⌉",
        r"$k=\lceil 10\ln n\rceil$",
        "tenlogn",
    ),
    KRule(
        "n/10",
        lambda n, d: n / 10,
        "k = ceil(n / 10)",
        "k = ⌈n/10⌉",
        r"$k=\lceil n/10\rceil$",
        "ntenth",
    ),
    KRule(
        "kprm",
        lambda n, d: math.e * (1 + 1 / d) * math.log(n),
        "k = ceil(e (1 + 1/d) ln n), the k-PRM* rule, d = dof (an addition to the spec's list)",
        "k-PRM*: ⌈e(1+1/d) ln n⌉ (addition)",
        r"$k$-PRM$^*$",
        "kprm",
        spec=False,
    ),
)
K_RULE_BY_NAME = {rule.name: rule for rule in K_RULE_TABLE}
K_RULES = tuple(rule.name for rule in K_RULE_TABLE)
# The five k rules of the spec's P1/P2 study.
SPEC_K_RULES = tuple(rule.name for rule in K_RULE_TABLE if rule.spec)
K_RULE_DOC = {rule.name: rule.doc for rule in K_RULE_TABLE}


def as_k(k) -> int:
    """A number of neighbours as a positive int: a positive integer as it is, a positive real
    (the course's drivers pass ``10 * np.log(n)`` and ``n / 10``) rounded up (ceil), so k = 46.05
    means 47 neighbours, the same k as the rule ``"10logn"`` at n = 100.

    Raises
    ------
    ValueError
        For a bool, a non-number, a non-finite number or a k <= 0.
    """
    if isinstance(k, (int, np.integer)) and not isinstance(k, (bool, np.bool_)):
        return positive_int(k, "k")
    return math.ceil(checks.positive(k, "k", "a positive integer or a positive real (rounded up)"))


def resolve_k(rule, n: int, dof: int) -> int:
    """The number of neighbours k for ``n`` milestones under ``rule``.

    Parameters
    ----------
    rule : int, float or str
        A positive integer (or its decimal string), a positive real (rounded up, ``as_k``), or
        the name of a rule of ``K_RULE_TABLE`` (``K_RULES``): ``"5"``, ``"10"``, ``"logn"`` =
        ceil(ln n), ``"10logn"`` = ceil(10 ln n), ``"n/10"`` = ceil(n / 10) and ``"kprm"`` =
        ceil(e (1 + 1/d) ln n).
    n : int
        Number of milestones (positive).
    dof : int
        Dimension d of the configuration space (used by ``"kprm"``).

    Returns
    -------
    int
        k >= 1.
    """
    n = positive_int(n, "n")
    if isinstance(rule, (int, float, np.integer, np.floating)) and not isinstance(
        rule, (bool, np.bool_)
    ):
        return as_k(rule)
    text = str(rule).strip().replace(" ", "")
    if text.isdigit():
        return positive_int(int(text), "k")
    if text in K_RULE_BY_NAME:
        return K_RULE_BY_NAME[text].k(n, dof)
    raise ValueError(
        f"unknown k rule {checks.shown(rule)}: expected a positive integer or one of {K_RULES}"
    )
