# `ttlab render configs/render_demo.yaml --out DIR`: one gun launch seen by every ceiling camera.
# Output: PNGs, frames.csv (the simulation time of every image), episode.mp4 and cameras.xml.
# The episode (sim/episode.h) runs on models/scene.xml (models_dir: another folder). An optional
# `ball: {position_m, velocity_mps, spin_radps}` section would replace the launch state.
timestep_s: 0.001
seed: 1                      # the ball gun's launch (sim/ball_gun.h defaults) serving robot a
cameras: 4                   # generated ceiling rig (sim/camera_rig.h); 0 keeps models/cameras.xml
duration_s: 1.0
frame_rate_hz: 180           # the lab's cameras (thesis section 1.1)
image:
  width_px: 640
  height_px: 480
  shadows: false             # ~8x slower with shadow-casting spot lights
  msaa_samples: 0            # 5-8x slower at 4 (render_bench)
output:
  png_every: 18              # every 18th frame (10 per simulated second) from every camera
  video: true
  video_fps: 30              # 6x slow motion
