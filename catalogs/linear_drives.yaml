# Linear drives (ball-screw axes) for prismatic joints. Keys: name, type (ball-screw), lead,
# rated_force, peak_force, max_speed, efficiency, mass, inertia (screw inertia at the motor
# shaft), diameter and length (the axis body as a cylinder along the joint axis; optional, see
# README.md), source, notes. Force ratings: the catalogues print the screw's basic dynamic load
# rating Ca (a life rating for 10^6 revolutions) and static rating C0a, not a thermal
# continuous force; Ca is used as the rated force and C0a as the peak force, both marked as
# estimates. Efficiency: HIWIN gives 0.85-0.95 for normal operation (HW-BS section 3.7); 0.90
# is used for all entries (estimate). Screw inertia is not printed for these axes; it is
# estimated from THK's shaft inertia per mm for d = 14 mm (2.96e-4 kg cm^2/mm, THK B-744/745),
# scaled by (d/14)^4 and multiplied by the rail length.
# Sources: HW-C = HIWIN "Compact" catalogue (www.hiwin.de), markdown copy in GitHub
# ArtemFilin1990/Mar, path 12_Прочее_сопутствующее/Прочее/www.hiwin.de.md @ 7b871a58 (section 3.3);
# THK = THK General Catalog "Linear motion systems", markdown copy in ArtemFilin1990/Mar
# @ 7b871a58 (pages A-417..A-423, B-292). Both are third-party text copies of vendor catalogues.
# Axial stiffness (optional key, accuracy model): not printed for these axes, every value is an
# estimate (rule in the field).
linear_drives:
  - name: HIWIN KK6005P rail 150
    type: ball-screw
    lead: 5 mm
    axial_stiffness: {value: 50 N/um, estimate: "not printed; screw shaft E A / L (E 206 GPa, root diameter 0.8 x 12 mm, full 150 mm length) in series with an equal nut and bearing stiffness"}
    rated_force: {value: 3744 N, estimate: "screw dynamic load rating used as rated force"}
    peak_force: {value: 6243 N, estimate: "screw static load rating used as peak force"}
    max_speed: 550 mm/s
    efficiency: {value: 0.90, estimate: "middle of HIWIN's 0.85-0.95"}
    mass: 1.5 kg
    diameter: {value: 56.4 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 and the rail length"}
    length: {value: 150 mm, derived: "the rail length of the entry, the axis body along the joint axis"}
    inertia: {value: 2.4e-6 kg m^2, estimate: "d12 screw: 2.96e-4 x (12/14)^4 kg cm^2/mm x 150 mm"}
    source: "HW-C section 3.3.1, 3.3.2, 3.3.6 (P grade, block A1, rail 150 mm)"
  - name: HIWIN KK6010P rail 150
    type: ball-screw
    lead: 10 mm
    axial_stiffness: {value: 50 N/um, estimate: "not printed; screw shaft E A / L (E 206 GPa, root diameter 0.8 x 12 mm, full 150 mm length) in series with an equal nut and bearing stiffness"}
    rated_force: {value: 2410 N, estimate: "screw dynamic load rating used as rated force"}
    peak_force: {value: 3743 N, estimate: "screw static load rating used as peak force"}
    max_speed: 1100 mm/s
    efficiency: {value: 0.90, estimate: "middle of HIWIN's 0.85-0.95"}
    mass: 1.5 kg
    diameter: {value: 56.4 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 and the rail length"}
    length: {value: 150 mm, derived: "the rail length of the entry, the axis body along the joint axis"}
    inertia: {value: 2.4e-6 kg m^2, estimate: "d12 screw: 2.96e-4 x (12/14)^4 kg cm^2/mm x 150 mm"}
    source: "HW-C section 3.3 (P grade, rail 150 mm; mass as KK6005)"
  - name: HIWIN KK8610P rail 340
    type: ball-screw
    lead: 10 mm
    axial_stiffness: {value: 34 N/um, estimate: "not printed; screw shaft E A / L (E 206 GPa, root diameter 0.8 x 15 mm, full 340 mm length) in series with an equal nut and bearing stiffness"}
    rated_force: {value: 7144 N, estimate: "screw dynamic load rating used as rated force"}
    peak_force: {value: 12642 N, estimate: "screw static load rating used as peak force"}
    max_speed: 740 mm/s
    efficiency: {value: 0.90, estimate: "middle of HIWIN's 0.85-0.95"}
    mass: 5.7 kg
    diameter: {value: 73.1 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 and the rail length"}
    length: {value: 340 mm, derived: "the rail length of the entry, the axis body along the joint axis"}
    inertia: {value: 1.33e-5 kg m^2, estimate: "d15 screw: 2.96e-4 x (15/14)^4 kg cm^2/mm x 340 mm"}
    source: "HW-C section 3.3 (P grade, rail 340 mm; stroke/mass mapping inferred: the table header follows the data)"
  - name: HIWIN KK8620P rail 340
    type: ball-screw
    lead: 20 mm
    axial_stiffness: {value: 34 N/um, estimate: "not printed; screw shaft E A / L (E 206 GPa, root diameter 0.8 x 15 mm, full 340 mm length) in series with an equal nut and bearing stiffness"}
    rated_force: {value: 4645 N, estimate: "screw dynamic load rating used as rated force"}
    peak_force: {value: 7655 N, estimate: "screw static load rating used as peak force"}
    max_speed: 1480 mm/s
    efficiency: {value: 0.90, estimate: "middle of HIWIN's 0.85-0.95"}
    mass: 5.7 kg
    diameter: {value: 73.1 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 and the rail length"}
    length: {value: 340 mm, derived: "the rail length of the entry, the axis body along the joint axis"}
    inertia: {value: 1.33e-5 kg m^2, estimate: "d15 screw: 2.96e-4 x (15/14)^4 kg cm^2/mm x 340 mm"}
    source: "HW-C section 3.3 (P grade, rail 340 mm; mass as KK8610, inferred mapping)"
  - name: THK SKR3306A rail 150
    type: ball-screw
    lead: 6 mm
    axial_stiffness: {value: 58 N/um, estimate: "not printed; screw shaft E A / L (E 206 GPa, root diameter 0.8 x 13 mm, full 150 mm length) in series with an equal nut and bearing stiffness"}
    rated_force: {value: 4400 N, estimate: "screw dynamic load rating Ca used as rated force"}
    peak_force: {value: 6290 N, estimate: "screw static load rating C0a used as peak force"}
    max_speed: 600 mm/s
    efficiency: {value: 0.90, estimate: "HIWIN's 0.85-0.95 range (no THK value read)"}
    mass: 1.7 kg
    diameter: {value: 60.1 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 and the rail length"}
    length: {value: 150 mm, derived: "the rail length of the entry, the axis body along the joint axis"}
    inertia: {value: 3.3e-6 kg m^2, estimate: "OD 13 screw: 2.96e-4 x (13/14)^4 kg cm^2/mm x 150 mm"}
    source: "THK A-417..A-423, B-292 (type A, rail 150 mm)"
  - name: THK SKR3310A rail 150
    type: ball-screw
    lead: 10 mm
    axial_stiffness: {value: 58 N/um, estimate: "not printed; screw shaft E A / L (E 206 GPa, root diameter 0.8 x 13 mm, full 150 mm length) in series with an equal nut and bearing stiffness"}
    rated_force: {value: 2700 N, estimate: "screw dynamic load rating Ca used as rated force"}
    peak_force: {value: 3780 N, estimate: "screw static load rating C0a used as peak force"}
    max_speed: 1000 mm/s
    efficiency: {value: 0.90, estimate: "HIWIN's 0.85-0.95 range (no THK value read)"}
    mass: 1.7 kg
    diameter: {value: 60.1 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 and the rail length"}
    length: {value: 150 mm, derived: "the rail length of the entry, the axis body along the joint axis"}
    inertia: {value: 3.3e-6 kg m^2, estimate: "OD 13 screw: 2.96e-4 x (13/14)^4 kg cm^2/mm x 150 mm"}
    source: "THK A-418, A-423 (type A, rail 150 mm)"
  - name: THK SKR3320A rail 150
    type: ball-screw
    lead: 20 mm
    axial_stiffness: {value: 58 N/um, estimate: "not printed; screw shaft E A / L (E 206 GPa, root diameter 0.8 x 13 mm, full 150 mm length) in series with an equal nut and bearing stiffness"}
    rated_force: {value: 2620 N, estimate: "screw dynamic load rating Ca used as rated force"}
    peak_force: {value: 3770 N, estimate: "screw static load rating C0a used as peak force"}
    max_speed: 2000 mm/s
    efficiency: {value: 0.90, estimate: "HIWIN's 0.85-0.95 range (no THK value read)"}
    mass: 1.7 kg
    diameter: {value: 60.1 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 and the rail length"}
    length: {value: 150 mm, derived: "the rail length of the entry, the axis body along the joint axis"}
    inertia: {value: 3.3e-6 kg m^2, estimate: "OD 13 screw: 2.96e-4 x (13/14)^4 kg cm^2/mm x 150 mm"}
    source: "THK A-418, A-423 (type A, rail 150 mm)"
