# Dam break on a wall: Hu & Kashiwagi (2004) experiment, thesis section 4.2.
# Thesis: 0.68 m x 0.12 m water column at the left of a 1.18 m wide tank,
# D0 = 0.004 m, alpha = 0.05, run to 1.0 s, probe A on the right wall near the floor.
# Reported: first peak exp 1576.90 Pa at 0.348 s (thesis ISPH 1668.23 Pa at 0.347 s);
# second peak exp 1192.30 Pa at 0.750 s; max E_den 0.016.
name: dam_break_hu_kashiwagi
description: Hu & Kashiwagi (2004) dam break, thesis 4.2 (mixed source term, alpha = 0.05)
particles:
  spacing: 0.004
  smoothing_ratio: 1.3     # h = 1.3 D0 (the thesis does not state h; see README)
geometry:
  # CHOSEN: the thesis gives no tank height; 1.0 m: the run-up jet on the right wall exceeds 0.5 m at D0 = 0.01 m (measured).
  tank: {length: 1.18, height: 1.0}
  fluid_blocks:
    - {name: column, origin: [0.0, 0.0], size: [0.68, 0.12]}
ppe:
  # the thesis's calibrated value; alpha: auto with alpha_auto: {height: 0.12, length: 0.5}
  # (H/L = 0.24, the ratio thesis 4.6 gives for this case) gives 0.0546 from the H/L fit
  alpha: 0.05
time:
  end: 1.0
  cfl: 0.1
output:
  interval: 0.01
probes:
  # CHOSEN: the thesis shows A on the right wall near the floor without a height; a public
  # ISPH input file of this case puts it 0.01 m above the floor.
  - name: A
    position: [1.18, 0.01]
    reference:   # drawn by `ispher plot DIR` (thesis 4.2: experiment of Hu & Kashiwagi, thesis ISPH)
      points:
        - {t: 0.348, value: 1576.9, label: experiment}
        - {t: 0.750, value: 1192.3, label: experiment}
        - {t: 0.347, value: 1668.2, label: thesis}
  # CHOSEN: the same point read as a 10 mm transducer face (the mean of the wall particles
  # within 5 mm); the sensor size is not given in the thesis. Reported beside A, not tuned.
  - {name: A_face, position: [1.18, 0.01], radius: 0.005}
