# Tsunami-like bore on a vertical wall (thesis 5.3; Robertson et al. 2013; CASES.md §5).
# Initial depth 2.66 m; the wave maker is the left wall (x = 0), fixed: the wave is the
# analytical solitary profile and velocities at t = 0 (as the thesis).
# Dimensions chosen here (the paper was not available):
#   - flat floor from the wave maker to x = 25.9 m (the public model of Oregon State's
#     large wave flume), then a 1:12 slope rising 2.36 m to the reef flat at x = 54.22 m;
#   - reef flat from x = 54.22 m to the vertical wall at x = 83 m, with 0.30 m of standing
#     water (2.66 - 2.36); wall and wave-maker tops at y = 5 m;
#   - initial crest at x = 20 m (eta at the wave maker 1.3 % of H for H = 0.532 m).
# Note: 2.66 m is 30.2 D0 at D0 = 0.088 m; the lattice fills whole rows, so the still water
# stands at 2.64 m, and the reef (2.36 m, off the lattice) keeps 3 rows: G_reef reads
# -0.036 m at rest (0.264 m of water instead of 0.30 m). At D0 = 0.1 m the still water
# stands at 2.7 m. The thesis does not say how it rounded; choose D0 (or the reef height)
# so that both are whole rows to avoid this.
# Small wave (default): H = 0.532 m, D0 = 0.088 m (about 15 400 fluid particles).
# Large wave: --set waves.solitary.amplitude=1.064 --set particles.spacing=0.1
# alpha: the thesis compares alpha = 1 (+55-60 % peak force) and alpha = 0 (-65-70 %)
# with its mixed value: --set ppe.alpha=1 | 0. Peak force at t = 17.67 s (small) and
# 14.63 s (large) after the start (thesis).
# Spray thrown over the 5 m walls by the breaking bore leaves the flow (guards.escaped: remove);
# before the spray rule (ISPHStep.SPRAY_SUPPORT) and this key the run stopped at 8.06 s and
# 9.35 s on such particles. With them it reaches 19.5 s: the bore hits the wall at 13.5 s
# (docs/validation.md, issue 4).
name: tsunami_bore_robertson
description: Solitary wave shoaling over a 1:12 slope onto a reef and hitting a vertical wall (thesis 5.3).
particles:
  spacing: 0.088
geometry:
  walls:
    - name: flume
      points: [[0.0, 5.0], [0.0, 0.0], [25.9, 0.0], [54.22, 2.36], [83.0, 2.36], [83.0, 5.0]]
  fluid_blocks:
    - {name: water, origin: [0.0, 0.0], size: [83.0, 2.66]}   # the part under slope and reef is dropped
waves:
  solitary: {amplitude: 0.532, depth: 2.66, crest_x: 20.0}
ppe:
  alpha: 0.05   # chosen: the thesis's mixed-source weight for this scene was not found in its text
time:
  end: 25.0
guards:
  escaped: remove
output:
  interval: 0.25
probes:
  - {name: F_wall, type: force, wall: flume, segments: [4, 4]}   # the vertical wall at x = 83 m, N/m
  - {name: G_flat, type: gauge, x: 20.0, datum: 2.66}
  - {name: G_reef, type: gauge, x: 70.0, datum: 2.66}
