# Link tubes: a discrete grid of outer diameters and wall thicknesses, and materials.
# The grid is a DESIGN CHOICE, not a supplier list (no full OD x wall series was at hand): it lies
# inside the range "about 10-150 mm OD and 1-25 mm wall" stated as commercially available for
# 6082-T6 aluminium tube and contains the stock sizes 35 x 2 mm and 40 x 3 mm
# (https://www.aerospace-aluminum.com/product/6082-t6-aluminium-tube).
outer_diameters: [20 mm, 25 mm, 30 mm, 35 mm, 40 mm, 50 mm, 60 mm, 80 mm]
wall_thicknesses: [1 mm, 1.5 mm, 2 mm, 3 mm, 4 mm]
materials:
  - name: Al 6061-T6
    density: 2700 kg/m^3
    yield_strength: 276 MPa
    youngs_modulus: 68.9 GPa
    shear_modulus: 26.0 GPa
    source: "https://www.mfgproto.com/aluminum-6061-t6-data-sheet/ (same values at https://www.glemco.com/capabilities/material-expertise/aluminum-6061-t6/)"
  - name: Al 7075-T6
    density: 2810 kg/m^3
    yield_strength: 430 MPa
    youngs_modulus: 71.7 GPa
    shear_modulus: {value: 27.0 GPa, estimate: "not printed; G = E / (2 (1 + nu)) with nu = 0.33 assumed"}
    source: "density: matweb 7075-T6 datasheet; yield: lower end of 'T6 >= 430-480 MPa' (http://piglix.com/piglix/7075_aluminium_alloy); E: wiki.av1.space 7075 aluminium alloy"
  - name: Steel S355
    density: 7850 kg/m^3
    yield_strength: 355 MPa
    youngs_modulus: 190 GPa
    shear_modulus: {value: 73.1 GPa, estimate: "not printed; G = E / (2 (1 + nu)) with nu = 0.3 assumed"}
    source: "http://www.jagdishmetal.com/productdetails/cs-seamless-round-pipe-s355-carbon-steel-round-seamless-pipe-s355 (yield for t <= 16 mm; E: the page's conservative 190 GPa); Re confirmed at https://constructalia.arcelormittal.com/en/steel-grades/s355"
