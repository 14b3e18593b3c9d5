"""An environment's reward, declared: a sum of terms over signals and controller errors,
and penalties for a fall and for the config's failed claims. No expression is evaluated."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from hpct.config.models import Strict


class Term(Strict):
    """``weight * form(x)`` added every step, x a plant ``signal`` or a controller's
    ``error`` (its own reference, the config's ``references:`` entry, minus its
    perception), taken at the observation the step ends on."""

    signal: str | None = Field(None, description="a plant signal")
    error: str | None = Field(None, description="a controller: reference - perception")
    weight: float = Field(-1.0, description="multiplies the term")
    form: Literal["abs", "square", "value"] = Field("abs", description="|x|, x^2 or x")

    @model_validator(mode="after")
    def _one_source(self) -> Term:
        if (self.signal is None) == (self.error is None):
            raise ValueError("a reward term needs exactly one of `signal` or `error`")
        return self


class Reward(Strict):
    """The reward of a step: the sum of ``terms`` plus ``alive``; ``fall`` is added on
    the step that terminates the episode (a fall, a divergence), ``claims`` times the
    number of the config's ``expect:`` claims that fail, on the episode's last step. With
    no terms given, the terms are -|error| of each controller of the top level."""

    terms: list[Term] = Field(default_factory=list)
    alive: float = Field(0.0, description="added every step")
    fall: float = Field(0.0, description="added when the episode terminates")
    claims: float = Field(0.0, description="times the failed claims, at the episode's end")
