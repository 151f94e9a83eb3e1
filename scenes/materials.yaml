# The built-in material library (scenes/README.md, "Material parameters and where they come from").
# A scene uses these names without a `materials:` entry; an entry of the same name in a scene overrides
# the fields it gives, and a new name adds a material. Read by sim::LoadMaterialLibrary from
# sim::DataDir() + "/scenes/materials.yaml".
#
# At the DW1000's channel 2 (3993.6 MHz, DW1000 datasheet; the eWINE data set in ../shared/data was
# recorded on that channel). From ITU-R P.2040-1 (07/2015) Table 3, eps_r = a * f^b (b = 0 for all of
# these) and sigma = c * f^d S/m, f in GHz (eq. 28/29); attenuation is the low-loss plane-wave value
# 8.686 * sigma * eta0 / (2 sqrt(eps_r)) dB/m (eta0 = 376.7 ohm), reflection loss the Fresnel loss at
# normal incidence, -20 log10 |(sqrt(eps_r) - 1) / (sqrt(eps_r) + 1)| dB.
# The built-in scenes (office, lobby, corridor) carry the same table in their own files, so that their
# output does not depend on this file.
materials:
  # ITU-R P.2040-1 Table 3 "Concrete": a = 5.24, c = 0.0462, d = 0.7822 -> sigma 0.137 S/m.
  concrete:     {relative_permittivity: 5.24, attenuation_db_per_m: 97.6, reflection_loss_db: 8.1,  color: [0.62, 0.60, 0.56, 0.45]}
  # ITU-R P.2040-1 Table 3 "Brick": a = 3.91, c = 0.0238, d = 0.16 -> sigma 0.030 S/m.
  brick:        {relative_permittivity: 3.91, attenuation_db_per_m: 24.6, reflection_loss_db: 9.7,  color: [0.70, 0.38, 0.28, 0.45]}
  # ITU-R P.2040-1 Table 3 "Plasterboard": a = 2.73, c = 0.0085, d = 0.9395 -> sigma 0.031 S/m.
  plasterboard: {relative_permittivity: 2.73, attenuation_db_per_m: 30.9, reflection_loss_db: 12.2, color: [0.90, 0.88, 0.80, 0.35]}
  # ITU-R P.2040-1 Table 3 "Wood": a = 1.99, c = 0.0047, d = 1.0718 -> sigma 0.021 S/m.
  wood:         {relative_permittivity: 1.99, attenuation_db_per_m: 24.1, reflection_loss_db: 15.4, color: [0.60, 0.42, 0.22, 0.55]}
  # ITU-R P.2040-1 Table 3 "Glass": a = 6.31, c = 0.0036, d = 1.3394 -> sigma 0.023 S/m.
  glass:        {relative_permittivity: 6.31, attenuation_db_per_m: 15.0, reflection_loss_db: 7.3,  color: [0.55, 0.80, 0.90, 0.25]}
  # Assumption: metal is opaque (ITU-R P.2040-1 Table 3 gives metal sigma = 10^7 S/m, a skin depth of
  # micrometres; 2000 dB/m stands for "beyond any link budget") and reflects almost fully (1 dB).
  metal:        {relative_permittivity: 1.0,  attenuation_db_per_m: 2000.0, reflection_loss_db: 1.0, color: [0.55, 0.57, 0.62, 0.70]}
  # Assumption, to be fitted: a person as an effective medium for the path diffracted around the body,
  # ~12 dB and ~0.25 m extra path for a 0.5 m crossing.
  human:        {relative_permittivity: 2.25, attenuation_db_per_m: 24.0, reflection_loss_db: 10.0, color: [0.85, 0.55, 0.45, 0.85]}
