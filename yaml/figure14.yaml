# Figure 14 of Wang, Jackson & Sundaresan (1997): density eigenfunctions of the dominant
# instability at points A, B and C for sink (e_w = 0.5) and source (0.97) walls, at the
# wavenumbers of the caption. Darker = denser; x scaled by two wavelengths as in the paper.
# Expect: A and B symmetric (one row of clumps on the centreline at A, two rows at Y = +-0.2
# at B), C antisymmetric (two rows near Y = +-0.05, dense facing dilute); sink and source
# walls almost indistinguishable.
scene: eigenfunction
problem: granular_channel
panels:
  - {nubar: 0.15, width: 33.3, e_w: 0.5, K: 0.68}
  - {nubar: 0.15, width: 33.3, e_w: 0.97, K: 0.52}
  - {nubar: 0.40, width: 33.3, e_w: 0.5, K: 0.13}
  - {nubar: 0.40, width: 33.3, e_w: 0.97, K: 0.17}
  - {nubar: 0.15, width: 66, e_w: 0.5, K: 3.97}
  - {nubar: 0.15, width: 66, e_w: 0.97, K: 4.77}
discretization: {method: chebyshev, N: 64}
