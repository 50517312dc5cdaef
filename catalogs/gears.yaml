# Gears for revolute joints. Values as printed in the source named per entry; fields marked
# `estimate:` are not printed (the reason is given). Keys: name, type (strain-wave | planetary),
# ratio, rated_torque, repeated_peak_torque, momentary_peak_torque, max_input_speed,
# input_inertia, efficiency, mass, diameter and length (housing; optional, see README.md), source,
# notes (optional).
# Harmonic Drive values are SECONDARY (a hand transcription of Harmonic Drive SE tables, HDS:
# github AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a); no efficiency is
# given there. Beckhoff planetary values are from the vendor's infosys pages; T2B (maximum
# acceleration torque, max 1000 cycles/h) is used as the repeated peak torque and T2Em.stop as
# the momentary peak torque; J1 is for the 14 mm clamping hub.
# Stiffness (optional keys, used by the accuracy model, docs/drivetrain.md): strain-wave gears
# give the three-segment torque-twist curve torsion_t1 <= torsion_t2, torsion_k1/k2/k3 (the
# size's values for the entry's ratio: 50, or >= 80) and tilting_stiffness (output bearing);
# planetary gears give torsional_rigidity (Ct21) and backlash (jt, standard). Sources per value
# (../shared/reference/stiffness.md).
gears:
  - name: Harmonic Drive size 11 i=50 (HFUS / CSF-11-50)
    type: strain-wave
    ratio: 50
    rated_torque: 3.5 N m
    repeated_peak_torque: 8.3 N m
    momentary_peak_torque: 17 N m
    max_input_speed: 8500 rpm
    torsion_t1: {value: 0.8 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 2 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 2200 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k2: {value: 3000 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k3: {value: 3200 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    input_inertia: 0.08e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 0.53 kg
    diameter: {value: 69.6 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 34.8 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "RD gearbox_db CSF-11-50-2A-R agrees on 3.5/8.3/17/8500"
  - name: Harmonic Drive CSG-14-50
    type: strain-wave
    ratio: 50
    rated_torque: 7 N m
    repeated_peak_torque: 23 N m
    momentary_peak_torque: 46 N m
    max_input_speed: 8500 rpm
    torsion_t1: {value: 2 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 6.9 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 3400 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k2: {value: 4700 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k3: {value: 5700 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 13 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.033e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 0.52 kg
    diameter: {value: 69.2 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 34.6 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
  - name: Harmonic Drive CSG-14-80
    type: strain-wave
    ratio: 80
    rated_torque: 10 N m
    repeated_peak_torque: 30 N m
    momentary_peak_torque: 58 N m
    max_input_speed: 8500 rpm
    torsion_t1: {value: 2 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 6.9 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 4700 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 6100 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 7100 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 13 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.033e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 0.52 kg
    diameter: {value: 69.2 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 34.6 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "momentary peak 58 Nm disagrees with the SHG-14 row of the same file (61/70)"
  - name: Harmonic Drive CSG-14-100
    type: strain-wave
    ratio: 100
    rated_torque: 10 N m
    repeated_peak_torque: 36 N m
    momentary_peak_torque: 58 N m
    max_input_speed: 8500 rpm
    torsion_t1: {value: 2 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 6.9 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 4700 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 6100 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 7100 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 13 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.033e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 0.52 kg
    diameter: {value: 69.2 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 34.6 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "momentary peak 58 Nm disagrees with the SHG-14 row of the same file (61/70)"
  - name: Harmonic Drive CSG-20-50
    type: strain-wave
    ratio: 50
    rated_torque: 33 N m
    repeated_peak_torque: 73 N m
    momentary_peak_torque: 127 N m
    max_input_speed: 6500 rpm
    torsion_t1: {value: 7 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 25 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 13000 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k2: {value: 18000 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k3: {value: 23000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 37 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.193e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 0.98 kg
    diameter: {value: 85.4 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 42.7 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "standard weight"
  - name: Harmonic Drive CSG-20-80
    type: strain-wave
    ratio: 80
    rated_torque: 44 N m
    repeated_peak_torque: 96 N m
    momentary_peak_torque: 165 N m
    max_input_speed: 6500 rpm
    torsion_t1: {value: 7 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 25 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 16000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 25000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 29000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 37 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.193e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 0.98 kg
    diameter: {value: 85.4 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 42.7 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "standard weight"
  - name: Harmonic Drive CSG-20-100
    type: strain-wave
    ratio: 100
    rated_torque: 52 N m
    repeated_peak_torque: 107 N m
    momentary_peak_torque: 191 N m
    max_input_speed: 6500 rpm
    torsion_t1: {value: 7 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 25 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 16000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 25000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 29000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 37 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.193e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 0.98 kg
    diameter: {value: 85.4 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 42.7 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "standard weight"
  - name: Harmonic Drive CSG-20-120
    type: strain-wave
    ratio: 120
    rated_torque: 52 N m
    repeated_peak_torque: 113 N m
    momentary_peak_torque: 191 N m
    max_input_speed: 6500 rpm
    torsion_t1: {value: 7 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 25 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 16000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 25000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 29000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 37 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.193e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 0.98 kg
    diameter: {value: 85.4 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 42.7 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "standard weight"
  - name: Harmonic Drive CSG-20-160
    type: strain-wave
    ratio: 160
    rated_torque: 52 N m
    repeated_peak_torque: 120 N m
    momentary_peak_torque: 191 N m
    max_input_speed: 6500 rpm
    torsion_t1: {value: 7 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 25 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 16000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 25000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 29000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 37 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.193e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 0.98 kg
    diameter: {value: 85.4 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 42.7 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "standard weight"
  - name: Harmonic Drive SHG-17-50
    type: strain-wave
    ratio: 50
    rated_torque: 21 N m
    repeated_peak_torque: 44 N m
    momentary_peak_torque: 91 N m
    max_input_speed: 7300 rpm
    torsion_t1: {value: 3.9 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 12 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 8100 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k2: {value: 11000 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k3: {value: 13000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 45 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.193e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 1.0 kg
    diameter: {value: 86.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 43.0 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft; momentary peaks disagree with the CSG-17 rows of the same file"
  - name: Harmonic Drive SHG-17-80
    type: strain-wave
    ratio: 80
    rated_torque: 29 N m
    repeated_peak_torque: 56 N m
    momentary_peak_torque: 113 N m
    max_input_speed: 7300 rpm
    torsion_t1: {value: 3.9 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 12 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 10000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 14000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 16000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 45 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.193e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 1.0 kg
    diameter: {value: 86.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 43.0 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft; momentary peaks disagree with the CSG-17 rows of the same file"
  - name: Harmonic Drive SHG-17-100
    type: strain-wave
    ratio: 100
    rated_torque: 31 N m
    repeated_peak_torque: 70 N m
    momentary_peak_torque: 143 N m
    max_input_speed: 7300 rpm
    torsion_t1: {value: 3.9 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 12 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 10000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 14000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 16000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 45 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.193e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 1.0 kg
    diameter: {value: 86.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 43.0 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft; momentary peaks disagree with the CSG-17 rows of the same file"
  - name: Harmonic Drive SHG-17-120
    type: strain-wave
    ratio: 120
    rated_torque: 31 N m
    repeated_peak_torque: 70 N m
    momentary_peak_torque: 112 N m
    max_input_speed: 7300 rpm
    torsion_t1: {value: 3.9 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 12 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 10000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 14000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 16000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 45 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 0.193e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 1.0 kg
    diameter: {value: 86.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 43.0 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft; momentary peaks disagree with the CSG-17 rows of the same file"
  - name: Harmonic Drive SHG-25-50
    type: strain-wave
    ratio: 50
    rated_torque: 51 N m
    repeated_peak_torque: 127 N m
    momentary_peak_torque: 242 N m
    max_input_speed: 5600 rpm
    torsion_t1: {value: 14 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 48 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 25000 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k2: {value: 34000 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k3: {value: 44000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 114 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 1.07e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 2.1 kg
    diameter: {value: 110.2 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 55.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft"
  - name: Harmonic Drive SHG-25-80
    type: strain-wave
    ratio: 80
    rated_torque: 82 N m
    repeated_peak_torque: 178 N m
    momentary_peak_torque: 332 N m
    max_input_speed: 5600 rpm
    torsion_t1: {value: 14 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 48 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 31000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 50000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 57000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 114 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 1.07e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 2.1 kg
    diameter: {value: 110.2 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 55.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft"
  - name: Harmonic Drive SHG-25-100
    type: strain-wave
    ratio: 100
    rated_torque: 87 N m
    repeated_peak_torque: 204 N m
    momentary_peak_torque: 369 N m
    max_input_speed: 5600 rpm
    torsion_t1: {value: 14 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 48 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 31000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 50000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 57000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 114 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 1.07e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 2.1 kg
    diameter: {value: 110.2 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 55.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft"
  - name: Harmonic Drive SHG-25-120
    type: strain-wave
    ratio: 120
    rated_torque: 87 N m
    repeated_peak_torque: 217 N m
    momentary_peak_torque: 395 N m
    max_input_speed: 5600 rpm
    torsion_t1: {value: 14 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 48 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 31000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 50000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 57000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 114 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 1.07e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 2.1 kg
    diameter: {value: 110.2 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 55.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft"
  - name: Harmonic Drive SHG-25-160
    type: strain-wave
    ratio: 160
    rated_torque: 87 N m
    repeated_peak_torque: 229 N m
    momentary_peak_torque: 408 N m
    max_input_speed: 5600 rpm
    torsion_t1: {value: 14 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 48 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 31000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 50000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 57000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 114 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 1.07e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 2.1 kg
    diameter: {value: 110.2 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 55.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft"
  - name: Harmonic Drive SHG-32-50
    type: strain-wave
    ratio: 50
    rated_torque: 99 N m
    repeated_peak_torque: 281 N m
    momentary_peak_torque: 497 N m
    max_input_speed: 4800 rpm
    torsion_t1: {value: 29 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 108 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 54000 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k2: {value: 78000 Nm/rad, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k3: {value: 98000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 290 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 2.85e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 4.5 kg
    diameter: {value: 142.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 71.0 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft"
  - name: Harmonic Drive SHG-32-80
    type: strain-wave
    ratio: 80
    rated_torque: 153 N m
    repeated_peak_torque: 395 N m
    momentary_peak_torque: 738 N m
    max_input_speed: 4800 rpm
    torsion_t1: {value: 29 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 108 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 67000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 110000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 120000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 290 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 2.85e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 4.5 kg
    diameter: {value: 142.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 71.0 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft"
  - name: Harmonic Drive SHG-32-100
    type: strain-wave
    ratio: 100
    rated_torque: 178 N m
    repeated_peak_torque: 433 N m
    momentary_peak_torque: 841 N m
    max_input_speed: 4800 rpm
    torsion_t1: {value: 29 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 108 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 67000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 110000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 120000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 290 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 2.85e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 4.5 kg
    diameter: {value: 142.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 71.0 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft"
  - name: Harmonic Drive SHG-32-120
    type: strain-wave
    ratio: 120
    rated_torque: 178 N m
    repeated_peak_torque: 459 N m
    momentary_peak_torque: 892 N m
    max_input_speed: 4800 rpm
    torsion_t1: {value: 29 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 108 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 67000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 110000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 120000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 290 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 2.85e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 4.5 kg
    diameter: {value: 142.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 71.0 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft"
  - name: Harmonic Drive SHG-32-160
    type: strain-wave
    ratio: 160
    rated_torque: 178 N m
    repeated_peak_torque: 484 N m
    momentary_peak_torque: 892 N m
    max_input_speed: 4800 rpm
    torsion_t1: {value: 29 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_t2: {value: 108 N m, source: "HD LLC CSF/CSG catalogue Tables 41/42 [vendor]"}
    torsion_k1: {value: 67000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k2: {value: 110000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    torsion_k3: {value: 120000 Nm/rad, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, shg/csg_torsional_data [secondary]"}
    tilting_stiffness: {value: 290 Nm/arcmin, source: "AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a, [secondary] (output-bearing tilting stiffness K_B)"}
    input_inertia: 2.85e-4 kg m^2
    efficiency: {value: 0.75, estimate: "no strain-wave efficiency in the source; a typical mid-load value assumed (it varies with load, speed and temperature)"}
    mass: 4.5 kg
    diameter: {value: 142.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 0.5 x diameter (strain-wave)"}
    length: {value: 71.0 mm, estimate: "not printed; housing rule of catalogs/README.md (length 0.5 x diameter)"}
    source: "HDS (AimanHaidar/harmonic-drive-selector data/reducers_tables.py @ e1df012a3366d98e99cdcad88013f568199a9ba2) [secondary]"
    notes: "hollow shaft"
  - name: Beckhoff TP004 MF i=4
    type: planetary
    ratio: 4
    rated_torque: 27 N m
    repeated_peak_torque: 66 N m
    momentary_peak_torque: 100 N m
    max_input_speed: 7500 rpm
    torsional_rigidity: {value: 12 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 4 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html (jt, standard backlash, maximum)"}
    input_inertia: 0.25 kg cm^2
    efficiency: 97 %
    mass: 1.4 kg
    diameter: {value: 66.7 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 100.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html"
  - name: Beckhoff TP004 MF i=5
    type: planetary
    ratio: 5
    rated_torque: 27 N m
    repeated_peak_torque: 66 N m
    momentary_peak_torque: 100 N m
    max_input_speed: 7500 rpm
    torsional_rigidity: {value: 12 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 4 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html (jt, standard backlash, maximum)"}
    input_inertia: 0.21 kg cm^2
    efficiency: 97 %
    mass: 1.4 kg
    diameter: {value: 66.7 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 100.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html"
  - name: Beckhoff TP004 MF i=7
    type: planetary
    ratio: 7
    rated_torque: 26 N m
    repeated_peak_torque: 66 N m
    momentary_peak_torque: 100 N m
    max_input_speed: 7500 rpm
    torsional_rigidity: {value: 11 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 4 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html (jt, standard backlash, maximum)"}
    input_inertia: 0.18 kg cm^2
    efficiency: 97 %
    mass: 1.4 kg
    diameter: {value: 66.7 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 100.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html"
  - name: Beckhoff TP004 MF i=8
    type: planetary
    ratio: 8
    rated_torque: 26 N m
    repeated_peak_torque: 42 N m
    momentary_peak_torque: 100 N m
    max_input_speed: 7500 rpm
    torsional_rigidity: {value: 8 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 4 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html (jt, standard backlash, maximum)"}
    input_inertia: 0.18 kg cm^2
    efficiency: 97 %
    mass: 1.4 kg
    diameter: {value: 66.7 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 100.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html"
  - name: Beckhoff TP004 MF i=10
    type: planetary
    ratio: 10
    rated_torque: 27 N m
    repeated_peak_torque: 42 N m
    momentary_peak_torque: 100 N m
    max_input_speed: 7500 rpm
    torsional_rigidity: {value: 8 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 4 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html (jt, standard backlash, maximum)"}
    input_inertia: 0.17 kg cm^2
    efficiency: 97 %
    mass: 1.4 kg
    diameter: {value: 66.7 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 100.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995082251.html"
  - name: Beckhoff TP010 MF i=4
    type: planetary
    ratio: 4
    rated_torque: 84 N m
    repeated_peak_torque: 172 N m
    momentary_peak_torque: 250 N m
    max_input_speed: 7500 rpm
    torsional_rigidity: {value: 32 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 3 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html (jt, standard backlash, maximum)"}
    input_inertia: 0.78 kg cm^2
    efficiency: 97 %
    mass: 3.8 kg
    diameter: {value: 93.1 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 139.6 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html"
  - name: Beckhoff TP010 MF i=5
    type: planetary
    ratio: 5
    rated_torque: 81 N m
    repeated_peak_torque: 172 N m
    momentary_peak_torque: 250 N m
    max_input_speed: 7500 rpm
    torsional_rigidity: {value: 33 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 3 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html (jt, standard backlash, maximum)"}
    input_inertia: 0.62 kg cm^2
    efficiency: 97 %
    mass: 3.8 kg
    diameter: {value: 93.1 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 139.6 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html"
  - name: Beckhoff TP010 MF i=7
    type: planetary
    ratio: 7
    rated_torque: 81 N m
    repeated_peak_torque: 172 N m
    momentary_peak_torque: 251 N m
    max_input_speed: 7500 rpm
    torsional_rigidity: {value: 30 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 3 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html (jt, standard backlash, maximum)"}
    input_inertia: 0.48 kg cm^2
    efficiency: 97 %
    mass: 3.8 kg
    diameter: {value: 93.1 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 139.6 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html"
  - name: Beckhoff TP010 MF i=8
    type: planetary
    ratio: 8
    rated_torque: 80 N m
    repeated_peak_torque: 126 N m
    momentary_peak_torque: 251 N m
    max_input_speed: 7500 rpm
    torsional_rigidity: {value: 23 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 3 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html (jt, standard backlash, maximum)"}
    input_inertia: 0.48 kg cm^2
    efficiency: 97 %
    mass: 3.8 kg
    diameter: {value: 93.1 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 139.6 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html"
  - name: Beckhoff TP010 MF i=10
    type: planetary
    ratio: 10
    rated_torque: 81 N m
    repeated_peak_torque: 126 N m
    momentary_peak_torque: 251 N m
    max_input_speed: 7500 rpm
    torsional_rigidity: {value: 23 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 3 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html (jt, standard backlash, maximum)"}
    input_inertia: 0.4 kg cm^2
    efficiency: 97 %
    mass: 3.8 kg
    diameter: {value: 93.1 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 139.6 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag2400_ba/8995369483.html"
  - name: Beckhoff NPS015 MF i=3
    type: planetary
    ratio: 3
    rated_torque: 17 N m
    repeated_peak_torque: 32 N m
    momentary_peak_torque: 80 N m
    max_input_speed: 8000 rpm
    torsional_rigidity: {value: 3.3 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 8 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (jt, standard backlash, maximum)"}
    input_inertia: 0.34 kg cm^2
    efficiency: 97 %
    mass: 1.8 kg
    diameter: {value: 72.6 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 108.8 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html"
  - name: Beckhoff NPS015 MF i=4
    type: planetary
    ratio: 4
    rated_torque: 18 N m
    repeated_peak_torque: 35 N m
    momentary_peak_torque: 80 N m
    max_input_speed: 8000 rpm
    torsional_rigidity: {value: 3.3 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 8 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (jt, standard backlash, maximum)"}
    input_inertia: 0.28 kg cm^2
    efficiency: 97 %
    mass: 1.8 kg
    diameter: {value: 72.6 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 108.8 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html"
  - name: Beckhoff NPS015 MF i=5
    type: planetary
    ratio: 5
    rated_torque: 21 N m
    repeated_peak_torque: 40 N m
    momentary_peak_torque: 80 N m
    max_input_speed: 8000 rpm
    torsional_rigidity: {value: 3.3 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 8 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (jt, standard backlash, maximum)"}
    input_inertia: 0.26 kg cm^2
    efficiency: 97 %
    mass: 1.8 kg
    diameter: {value: 72.6 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 108.8 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html"
  - name: Beckhoff NPS015 MF i=7
    type: planetary
    ratio: 7
    rated_torque: 21 N m
    repeated_peak_torque: 40 N m
    momentary_peak_torque: 80 N m
    max_input_speed: 8000 rpm
    torsional_rigidity: {value: 3.3 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 8 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (jt, standard backlash, maximum)"}
    input_inertia: 0.24 kg cm^2
    efficiency: 97 %
    mass: 1.8 kg
    diameter: {value: 72.6 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 108.8 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html"
  - name: Beckhoff NPS015 MF i=8
    type: planetary
    ratio: 8
    rated_torque: 19 N m
    repeated_peak_torque: 35 N m
    momentary_peak_torque: 80 N m
    max_input_speed: 8000 rpm
    torsional_rigidity: {value: 2.8 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 8 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (jt, standard backlash, maximum)"}
    input_inertia: 0.23 kg cm^2
    efficiency: 97 %
    mass: 1.8 kg
    diameter: {value: 72.6 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 108.8 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html"
  - name: Beckhoff NPS015 MF i=10
    type: planetary
    ratio: 10
    rated_torque: 19 N m
    repeated_peak_torque: 35 N m
    momentary_peak_torque: 80 N m
    max_input_speed: 8000 rpm
    torsional_rigidity: {value: 2.8 Nm/arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (Ct21, maximum torsional rigidity)"}
    backlash: {value: 8 arcmin, source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html (jt, standard backlash, maximum)"}
    input_inertia: 0.23 kg cm^2
    efficiency: 97 %
    mass: 1.8 kg
    diameter: {value: 72.6 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 1.5 x diameter (planetary)"}
    length: {value: 108.8 mm, estimate: "not printed; housing rule of catalogs/README.md (length 1.5 x diameter)"}
    source: "Beckhoff https://infosys.beckhoff.com/content/1033/ag3300_ba/8881782411.html"
