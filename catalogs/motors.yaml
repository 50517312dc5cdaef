# Servo motors. Every value is read from the source named in `source` (or in the field's own
# `source`), or carries `derived:` (computed from printed values, the rule is given) or
# `estimate:` (not printed; the reason is given). Units are part of every value.
# Keys: name, vendor, source, rated_torque (continuous), peak_torque, rated_speed (optional),
# max_speed, rotor_inertia, mass, diameter (optional), length (optional; housing, see README.md), notes (optional).
motors:
  - name: maxon EC 45 flat 30 W 24 V (339281)
    vendor: maxon
    source: "maxon datasheet '200142 Motor 30 Watt' (copy), 24 V Hall column; mass and inertia: ekrimsk/MGDB Maxon/maxon_motors.csv row MM_339281 [secondary]"
    rated_torque: 55.3 mNm
    peak_torque: {value: 165.9 mNm, estimate: "no peak torque printed; 3 x the continuous rating, below the 253 mNm stall torque"}
    rated_speed: 2940 rpm
    max_speed: {value: 4380 rpm, derived: "no-load speed at 24 V, the speed limit at that supply"}
    rotor_inertia: 9.25e-6 kg m^2
    mass: 0.075 kg
    length: {value: 13.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 with the printed diameter"}
    diameter: 42.9 mm
  - name: maxon EC 45 flat 50 W 24 V (651606..651613)
    vendor: maxon
    source: "maxon catalogue https://online.flippingbook.com/view/1042987/321, 24 V row (field order inferred from flattened text)"
    rated_torque: 91.1 mNm
    peak_torque: {value: 273.3 mNm, estimate: "no peak torque printed; 3 x the continuous rating, below the 918 mNm stall torque"}
    rated_speed: 5170 rpm
    max_speed: {value: 6250 rpm, derived: "no-load speed at 24 V (mechanical limit 10 000 rpm)"}
    rotor_inertia: 135 g cm^2
    mass: {value: 0.109 kg, estimate: "not in the rows read; the 30 W EC 45 flat mass 0.075 kg scaled by the rotor-inertia ratio 135/92.5"}
    length: {value: 18.3 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 with the printed diameter"}
    diameter: 43.5 mm
  - name: maxon EC 45 flat 50 W 48 V (651606..651613)
    vendor: maxon
    source: "maxon catalogue https://online.flippingbook.com/view/1042987/321, 48 V row (field order inferred from flattened text)"
    rated_torque: 102 mNm
    peak_torque: {value: 306 mNm, estimate: "no peak torque printed; 3 x the continuous rating, below the 1040 mNm stall torque"}
    rated_speed: 4710 rpm
    max_speed: {value: 5830 rpm, derived: "no-load speed at 48 V from k_T 78.6 mNm/A: k_n = 30000/(pi k_T) = 121.5 rpm/V"}
    rotor_inertia: 135 g cm^2
    mass: {value: 0.109 kg, estimate: "not in the rows read; the 30 W EC 45 flat mass 0.075 kg scaled by the rotor-inertia ratio 135/92.5"}
    length: {value: 18.3 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 with the printed diameter"}
    diameter: 43.5 mm
  - name: maxon EC 45 flat 70 W 24 V
    vendor: maxon
    source: "maxon catalogue https://online.flippingbook.com/view/1042987/324, 24 V row, 'Motor Data (provisional)' (field order inferred)"
    rated_torque: 134 mNm
    peak_torque: {value: 402 mNm, estimate: "no peak torque printed; 3 x the continuous rating, below the 1690 mNm stall torque"}
    rated_speed: 4750 rpm
    max_speed: {value: 5600 rpm, derived: "no-load speed at 24 V (mechanical limit 10 000 rpm)"}
    rotor_inertia: 181 g cm^2
    mass: {value: 0.147 kg, estimate: "not in the rows read; the 30 W EC 45 flat mass 0.075 kg scaled by the rotor-inertia ratio 181/92.5"}
    length: {value: 24.7 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 with the printed diameter"}
    diameter: 43.5 mm
  - name: maxon EC-i 40 100 W 48 V (488607)
    vendor: maxon
    source: "third-party transcription of the maxongroup product page 488607 [secondary]"
    rated_torque: 224 mNm
    peak_torque: {value: 672 mNm, estimate: "'No peak torque is printed'; 3 x the continuous rating, below the 2080 mNm stall torque"}
    rated_speed: 4390 rpm
    max_speed: {value: 5000 rpm, derived: "no-load speed at 48 V"}
    rotor_inertia: 44 g cm^2
    mass: 390 g
    diameter: {value: 40 mm, estimate: "not in the rows read; maxon names the motor by its outer diameter (EC-i 40)"}
    length: {value: 77.6 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3 with the 40 mm diameter"}
  - name: Beckhoff AM8011-wByz
    vendor: Beckhoff
    source: "Beckhoff AM8000 user manual, https://manualmachine.com/beckhoff/am8000/1503520-user-manual (without brake)"
    rated_torque: {value: 0.20 N m, derived: "standstill torque M0 used as the continuous rating (rated torque Mn not in the table read)"}
    peak_torque: {value: 0.60 N m, estimate: "no peak torque in the table; Beckhoff gives I0max about 5 x I0; 3 x M0 taken as a conservative value"}
    rated_speed: 8000 rpm
    max_speed: {value: 8000 rpm, estimate: "maximum speed not printed; the rated speed (230 V) is used"}
    rotor_inertia: 0.0294 kg cm^2
    mass: 0.62 kg
    diameter: {value: 46.2 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 2 x diameter"}
    length: {value: 92.4 mm, estimate: "not printed; housing rule of catalogs/README.md (length 2 x diameter)"}
  - name: Beckhoff AM8012-wCyz
    vendor: Beckhoff
    source: "Beckhoff AM8000 user manual, https://manualmachine.com/beckhoff/am8000/1503520-user-manual (without brake)"
    rated_torque: {value: 0.38 N m, derived: "standstill torque M0 used as the continuous rating (rated torque Mn not in the table read)"}
    peak_torque: {value: 1.14 N m, estimate: "no peak torque in the table; Beckhoff gives I0max about 5 x I0; 3 x M0 taken as a conservative value"}
    rated_speed: 8000 rpm
    max_speed: {value: 8000 rpm, estimate: "maximum speed not printed; the rated speed (230 V) is used"}
    rotor_inertia: 0.0482 kg cm^2
    mass: 0.74 kg
    diameter: {value: 49.0 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 2 x diameter"}
    length: {value: 98.0 mm, estimate: "not printed; housing rule of catalogs/README.md (length 2 x diameter)"}
  - name: Beckhoff AM8013-wDyz
    vendor: Beckhoff
    source: "Beckhoff AM8000 user manual, https://manualmachine.com/beckhoff/am8000/1503520-user-manual (without brake)"
    rated_torque: {value: 0.52 N m, derived: "standstill torque M0 used as the continuous rating (rated torque Mn not in the table read)"}
    peak_torque: {value: 1.56 N m, estimate: "no peak torque in the table; Beckhoff gives I0max about 5 x I0; 3 x M0 taken as a conservative value"}
    rated_speed: 8000 rpm
    max_speed: {value: 8000 rpm, estimate: "maximum speed not printed; the rated speed (230 V) is used"}
    rotor_inertia: 0.0670 kg cm^2
    mass: 0.86 kg
    diameter: {value: 51.5 mm, estimate: "not printed; housing rule of catalogs/README.md: a solid cylinder of the catalog mass at 4000 kg/m^3, length 2 x diameter"}
    length: {value: 103.1 mm, estimate: "not printed; housing rule of catalogs/README.md (length 2 x diameter)"}
  - name: Allied Motion MegaFlux MF0060020 48 V (frameless)
    vendor: Allied Motion
    source: "ekrimsk/MGDB Allied_Motion/allied_motion_motors.csv @ 215caccec6e05a58fdcdce14956d658853bf5128 (community transcription of datasheets) [secondary]"
    rated_torque: {value: 0.5395 N m, derived: "k_t 0.13 Nm/A x I_nom 4.15 A"}
    peak_torque: 5.3 N m
    max_speed: {value: 354 rad/s, derived: "no-load speed at 48 V"}
    rotor_inertia: 4.3e-5 kg m^2
    mass: 0.27 kg
    diameter: {value: 60 mm, estimate: "not in the source rows; the frame size in the part number MF0060... read as the stator outer diameter"}
    length: {value: 20 mm, estimate: "not in the source rows; the stack code ...020 of the part number read as the stack length"}
    notes: "frameless kit: mass without housing or bearings; no rated speed given"
  - name: Allied Motion MegaFlux MF0076032 48 V (frameless)
    vendor: Allied Motion
    source: "ekrimsk/MGDB Allied_Motion/allied_motion_motors.csv @ 215caccec6e05a58fdcdce14956d658853bf5128 (community transcription of datasheets) [secondary]"
    rated_torque: {value: 1.3503 N m, derived: "k_t 0.21 Nm/A x I_nom 6.43 A"}
    peak_torque: 14.0 N m
    max_speed: {value: 220 rad/s, derived: "no-load speed at 48 V"}
    rotor_inertia: 1.5e-4 kg m^2
    mass: 0.65 kg
    diameter: {value: 76 mm, estimate: "not in the source rows; the frame size in the part number MF0076... read as the stator outer diameter"}
    length: {value: 32 mm, estimate: "not in the source rows; the stack code ...032 of the part number read as the stack length"}
    notes: "frameless kit: mass without housing or bearings; no rated speed given"
  - name: Allied Motion MegaFlux MF0095032 48 V (frameless)
    vendor: Allied Motion
    source: "ekrimsk/MGDB Allied_Motion/allied_motion_motors.csv @ 215caccec6e05a58fdcdce14956d658853bf5128 (community transcription of datasheets) [secondary]"
    rated_torque: {value: 2.56 N m, derived: "k_t 0.2 Nm/A x I_nom 12.8 A"}
    peak_torque: 31.0 N m
    max_speed: {value: 222 rad/s, derived: "no-load speed at 48 V"}
    rotor_inertia: 3.7e-4 kg m^2
    mass: 1.03 kg
    diameter: {value: 95 mm, estimate: "not in the source rows; the frame size in the part number MF0095... read as the stator outer diameter"}
    length: {value: 32 mm, estimate: "not in the source rows; the stack code ...032 of the part number read as the stack length"}
    notes: "frameless kit: mass without housing or bearings; no rated speed given"
  - name: Allied Motion MegaFlux MF0127032 48 V (frameless)
    vendor: Allied Motion
    source: "ekrimsk/MGDB Allied_Motion/allied_motion_motors.csv @ 215caccec6e05a58fdcdce14956d658853bf5128 (community transcription of datasheets) [secondary]"
    rated_torque: {value: 5.301 N m, derived: "k_t 0.31 Nm/A x I_nom 17.1 A"}
    peak_torque: 40.8 N m
    max_speed: {value: 148 rad/s, derived: "no-load speed at 48 V"}
    rotor_inertia: 9.9e-4 kg m^2
    mass: 1.72 kg
    diameter: {value: 127 mm, estimate: "not in the source rows; the frame size in the part number MF0127... read as the stator outer diameter"}
    length: {value: 32 mm, estimate: "not in the source rows; the stack code ...032 of the part number read as the stack length"}
    notes: "frameless kit: mass without housing or bearings; no rated speed given"
  - name: Allied Motion MegaFlux MF0150050 48 V (frameless)
    vendor: Allied Motion
    source: "ekrimsk/MGDB Allied_Motion/allied_motion_motors.csv @ 215caccec6e05a58fdcdce14956d658853bf5128 (community transcription of datasheets) [secondary]"
    rated_torque: {value: 13.4054 N m, derived: "k_t 0.691 Nm/A x I_nom 19.4 A"}
    peak_torque: 111.2 N m
    max_speed: {value: 65 rad/s, derived: "no-load speed at 48 V"}
    rotor_inertia: 2.5e-3 kg m^2
    mass: 5.62 kg
    diameter: {value: 150 mm, estimate: "not in the source rows; the frame size in the part number MF0150... read as the stator outer diameter"}
    length: {value: 50 mm, estimate: "not in the source rows; the stack code ...050 of the part number read as the stack length"}
    notes: "frameless kit: mass without housing or bearings; no rated speed given"
  - name: Allied Motion MegaFlux MF0210050 48 V (frameless)
    vendor: Allied Motion
    source: "ekrimsk/MGDB Allied_Motion/allied_motion_motors.csv @ 215caccec6e05a58fdcdce14956d658853bf5128 (community transcription of datasheets) [secondary]"
    rated_torque: {value: 36.4738 N m, derived: "k_t 0.649 Nm/A x I_nom 56.2 A"}
    peak_torque: 290 N m
    max_speed: {value: 71 rad/s, derived: "no-load speed at 48 V"}
    rotor_inertia: 9.1e-3 kg m^2
    mass: 8.3 kg
    diameter: {value: 210 mm, estimate: "not in the source rows; the frame size in the part number MF0210... read as the stator outer diameter"}
    length: {value: 50 mm, estimate: "not in the source rows; the stack code ...050 of the part number read as the stack length"}
    notes: "frameless kit: mass without housing or bearings; no rated speed given"
  - name: Allied Motion MegaFlux MF0255050 48 V (frameless)
    vendor: Allied Motion
    source: "ekrimsk/MGDB Allied_Motion/allied_motion_motors.csv @ 215caccec6e05a58fdcdce14956d658853bf5128 (community transcription of datasheets) [secondary]"
    rated_torque: {value: 54.936 N m, derived: "k_t 1.26 Nm/A x I_nom 43.6 A"}
    peak_torque: 398 N m
    max_speed: {value: 36 rad/s, derived: "no-load speed at 48 V"}
    rotor_inertia: 1.9e-2 kg m^2
    mass: 10.47 kg
    diameter: {value: 255 mm, estimate: "not in the source rows; the frame size in the part number MF0255... read as the stator outer diameter"}
    length: {value: 50 mm, estimate: "not in the source rows; the stack code ...050 of the part number read as the stack length"}
    notes: "frameless kit: mass without housing or bearings; no rated speed given"
