"""Monte-Carlo robustness of a capture: how often it succeeds when the world differs from the scenario."""
