"""The control core: numpy only, no physics. Controller banks, linkages, the hierarchy tick."""
