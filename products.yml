# Real inertial measurement units against the specification (chapter
# "Real sensors"). One entry per product; a reader adds a product by adding an
# entry. Every figure is a string with a unit (pint syntax; "g0" is the
# standard gravity 9.80665 m/s^2, so "25 ug0" is 25 micro-g), or null where the
# datasheet does not publish it ("not published" in the book). Figures are
# the typical published datasheet values, 1-sigma where the datasheet says so.
#
# WHICH FIGURE: datasheets publish different things under "bias":
#   in-run bias stability  (Allan-variance floor, minutes; the smallest number)
#   bias repeatability     (turn-on to turn-on, over life/temperature; larger)
#   initial offset         (consumer MEMS: zero-rate / zero-g output tolerance)
# The drift row of the table is a constant drift over the outage, which an
# uncalibrated turn-on bias is; an in-run stability figure is the right one
# only after the bias has been estimated (e.g. by the INS/GNSS filter before
# the outage). Each figure's `figure` field says which one it is; compare
# like with like.
#
# Fields of each product:
#   name, manufacturer, grade (navigation | tactical | industrial | consumer),
#   source (a key of book/references.bib), figures: one entry per table row
#   (gyro.drift, gyro.scale_factor, gyro.misalignment, accel.bias,
#   accel.scale_factor, accel.misalignment) with `value` and `figure`
#   (what the datasheet figure is); an entry may carry its own `source`.

products:
  - name: HG9900
    manufacturer: Honeywell
    grade: navigation
    source: honeywell_hg9900
    figures:
      gyro.drift: {value: "0.003 deg/hour", figure: "gyro bias stability (1 sigma)"}
      gyro.scale_factor: {value: "5 ppm", figure: "gyro scale factor stability (1 sigma)"}
      gyro.misalignment: {value: null, figure: "not published in the datasheet summary"}
      accel.bias: {value: "25 ug0", figure: "accelerometer bias (1 sigma)"}
      accel.scale_factor: {value: "100 ppm", figure: "accelerometer scale factor stability (1 sigma)"}
      accel.misalignment: {value: null, figure: "not published in the datasheet summary"}

  - name: HG1700 (AG58)
    manufacturer: Honeywell
    grade: tactical
    source: honeywell_hg1700
    figures:
      gyro.drift: {value: "1 deg/hour", figure: "gyro bias repeatability (1 sigma)"}
      gyro.scale_factor: {value: "150 ppm", figure: "gyro scale factor accuracy (1 sigma)"}
      gyro.misalignment: {value: null, figure: "not published in the datasheet summary"}
      accel.bias: {value: "1 mg0", figure: "accelerometer bias repeatability (1 sigma)"}
      accel.scale_factor: {value: "300 ppm", figure: "accelerometer scale factor accuracy (1 sigma)"}
      accel.misalignment: {value: null, figure: "not published in the datasheet summary"}

  - name: LN-200
    manufacturer: Northrop Grumman
    grade: tactical
    source: northrop_ln200
    figures:
      gyro.drift: {value: "1 deg/hour", figure: "gyro bias repeatability (1 sigma), best of the published 1-10 deg/h range"}
      gyro.scale_factor: {value: "100 ppm", figure: "gyro scale factor stability (1 sigma)"}
      gyro.misalignment: {value: null, figure: "not published in the datasheet summary"}
      accel.bias: {value: "300 ug0", figure: "accelerometer bias repeatability (1 sigma), upper end of the published 200-300 ug range"}
      accel.scale_factor: {value: "300 ppm", figure: "accelerometer scale factor stability (1 sigma)"}
      accel.misalignment: {value: null, figure: "not published in the datasheet summary"}

  - name: STIM300
    manufacturer: Safran Sensonor
    grade: industrial
    source: safran_stim300
    figures:
      gyro.drift: {value: "0.3 deg/hour", figure: "gyro in-run bias instability (Allan variance)"}
      gyro.scale_factor: {value: "500 ppm", figure: "gyro scale factor accuracy"}
      gyro.misalignment: {value: "1 mrad", figure: "gyro axis misalignment"}
      accel.bias: {value: "0.05 mg0", figure: "accelerometer in-run bias instability (Allan variance, 10 g range)"}
      accel.scale_factor: {value: null, figure: "not used here (figure not known with confidence offline)"}
      accel.misalignment: {value: "1 mrad", figure: "accelerometer axis misalignment"}

  - name: ADIS16495
    manufacturer: Analog Devices
    grade: industrial
    source: adi_adis16495
    figures:
      gyro.drift: {value: "0.8 deg/hour", figure: "gyro in-run bias stability (ADIS16495-1)"}
      gyro.scale_factor: {value: null, figure: "not used here (figure not known with confidence offline)"}
      gyro.misalignment: {value: null, figure: "not used here (figure not known with confidence offline)"}
      accel.bias: {value: "3.2 ug0", figure: "accelerometer in-run bias stability"}
      accel.scale_factor: {value: null, figure: "not used here (figure not known with confidence offline)"}
      accel.misalignment: {value: null, figure: "not used here (figure not known with confidence offline)"}

  - name: MTi-630
    manufacturer: Xsens
    grade: industrial
    source: xsens_mti600
    figures:
      gyro.drift: {value: "8 deg/hour", figure: "gyro in-run bias stability"}
      gyro.scale_factor: {value: null, figure: "not used here (figure not known with confidence offline)"}
      gyro.misalignment: {value: null, figure: "not used here (figure not known with confidence offline)"}
      accel.bias: {value: null, figure: "not used here (figure not known with confidence offline)"}
      accel.scale_factor: {value: null, figure: "not used here (figure not known with confidence offline)"}
      accel.misalignment: {value: null, figure: "not used here (figure not known with confidence offline)"}

  - name: MPU-6050
    manufacturer: InvenSense
    grade: consumer
    source: invensense_mpu6050
    figures:
      gyro.drift: {value: "20 deg/s", figure: "gyro initial zero-rate output tolerance (not a stability)"}
      gyro.scale_factor: {value: "3 %", figure: "gyro sensitivity scale factor tolerance (initial, 25 C)"}
      gyro.misalignment: {value: "2 %", figure: "gyro cross-axis sensitivity, read as 0.02 rad"}
      accel.bias: {value: "50 mg0", figure: "accelerometer initial zero-g output tolerance, X and Y axes"}
      accel.scale_factor: {value: "3 %", figure: "accelerometer initial calibration tolerance"}
      accel.misalignment: {value: "2 %", figure: "accelerometer cross-axis sensitivity, read as 0.02 rad"}
