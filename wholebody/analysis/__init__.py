"""Analysis of recorded runs: pure functions of a run's time series (the record's channels) and
small probes, used by the measurement scripts (scripts/plant_response.py, docs/engines.md
"Disagreements, each explained"). One concept per module:

- :mod:`.frequency_response`: least-squares phasors, the closed-loop (indirect) plant estimate;
- :mod:`.multisine`: the dither and its frequencies;
- :mod:`.contact_phases`: touchdowns, lift-offs, uninterrupted stretches, single / double support;
- :mod:`.zmp_jumps`: one-sample CoP jumps (per axis, both axes), the running median, the command's
  500 Hz alternation;
- :mod:`.command_margin`: the commanded ZMP's margin in the recorded support polygon;
- :mod:`.step_response`: rectangles predicted from a step response;
- :mod:`.creep`: stance creep, the viscous creep law;
- :mod:`.foot_load`: loaded intervals, an error split by a foot's load;
- :mod:`.com_split`: the CoM's displacement split into feet and joints;
- :mod:`.law_terms`: the law (6)'s position and velocity terms;
- :mod:`.box_creep`: MuJoCo's in-cone creep of a free box.
"""
