// A blob driven by POV-Ray's clock: a small blob orbits a large one and
// merges with it as it passes close. Render with
//   povray +KFI0 +KFF47 clock_blob.pov
// or
//   blobtree render clock_blob.pov --frames 0..=47 -o frame_##.png
#version 3.7;
global_settings { assumed_gamma 1.0 }
camera {
  location <0, 2.5, -7>
  right -x*1.333333
  up y
  angle 45
  look_at <0, 0, 0>
}
light_source { <-5, 8, -6> color rgb <1, 1, 1> }
background { color rgb <0.1, 0.12, 0.18> }
#declare Angle = clock * 2 * pi;
#declare Orbit = 1.6 + 0.9 * cos(2 * Angle);
blob {
  threshold 0.5
  sphere { <0, 0, 0>, 1.8, 1.0 }
  sphere { <Orbit * cos(Angle), 0.3 * sin(Angle), Orbit * sin(Angle)>, 1.2, 1.0 }
  texture { pigment { color rgb <0.3, 0.6, 0.95> } finish { ambient 0.1 diffuse 0.8 specular 0 phong 0 } }
}
