# expect-key: units
# why: a ground scene needs at least one unit.
environment: {type: ground}
units: []
