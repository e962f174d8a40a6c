"""Top-level episode settings: charge_llm_latency is auto by default, explicit values are honoured."""

from __future__ import annotations

import pytest
from hydra import compose, initialize_config_module

from cogexplore.core.errors import ConfigError
from cogexplore.core.pipeline import episode_settings


def test_the_shipped_config_charges_model_latency_automatically():
    with initialize_config_module(config_module="cogexplore.conf", version_base="1.3"):
        cfg = compose(config_name="config")
        forced = compose(config_name="config", overrides=["charge_llm_latency=false"])
    assert cfg.charge_llm_latency == "auto" and episode_settings(cfg).charge_llm_latency is None
    assert episode_settings(forced).charge_llm_latency is False


@pytest.mark.parametrize(("value", "resolved"), [("auto", None), ("AUTO", None), (True, True), (False, False)])
def test_charge_llm_latency_values(value, resolved):
    assert episode_settings({"charge_llm_latency": value}).charge_llm_latency is resolved


def test_missing_key_means_auto():
    assert episode_settings({}).charge_llm_latency is None


@pytest.mark.parametrize("bad", ["maybe", 1, None, [True]])
def test_a_bad_charge_llm_latency_is_one_line_naming_itself(bad):
    with pytest.raises(ConfigError, match=r"^charge_llm_latency: expected auto, true or false, got ") as e:
        episode_settings({"charge_llm_latency": bad})
    assert "\n" not in str(e.value)
