# Reflection of a solitary wave by the absorbing zone (issue 4; thesis 3.27-3.28).
# The wave of cases/solitary_flat.yaml (A/d = 0.2, d = 0.15 m) at D0 = 0.015 m (d/10) in a
# longer channel, so that the gauge G_ref sees the incident and the reflected wave apart:
# crest at 7 d, G_ref at 15 d, absorbing zone [23 d, 43 d] (20 d long; the wave is about
# 15 d long between its 1 % points); the reflection from the zone's start returns to G_ref
# about 16 d / c = 1.8 s after the incident crest, the end wall's echo about 56 d / c =
# 6.9 s after it, so the record runs to 9 s to hold it.
# Default: a sponge layer (Israeli & Orszag 1981), damping rate sigma = sigma_max (s/L)^2,
# u <- u exp(-sigma dt); sigma_max = 5 /s gives exp(-sigma_max L / (3 c)) ~ 2 % over the
# round trip (tools/sponge_1d.py: 2.7 % reflected in linear shallow water). Measured
# (python tools/validate_solitary.py --reflection, docs/validation.md): reflected crest 14.4 % of the
# incident (noise floor about 6 %), the thesis form 32.9 % in this 20 d zone and 64.9 % in
# the 10 d one. The thesis form: --set waves.absorbing.0.form=thesis --set
# waves.absorbing.0.sigma_max=null (f of eq. 3.28 every step).
name: solitary_absorbing
description: Solitary wave A/d = 0.2 running into an absorbing zone; gauge 8 d before it.
particles:
  spacing: 0.015
geometry:
  tank: {length: 6.45, height: 0.3}
  fluid_blocks:
    - {name: still_water, origin: [0.0, 0.0], size: [6.45, 0.15]}
waves:
  solitary: {amplitude: 0.03, depth: 0.15, crest_x: 1.05}
  absorbing:
    - {side: right, length: 3.0, form: sponge, sigma_max: 5.0}   # power 2 (default)
ppe:
  alpha: 0.05
time:
  end: 9.0
output:
  format: none
probes:
  - {name: G_ref, type: gauge, x: 2.25, datum: 0.15}
  - {name: G_zone, type: gauge, x: 3.45, datum: 0.15}   # the zone's start line
