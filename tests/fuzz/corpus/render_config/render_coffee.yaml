# `ttlab render configs/render_coffee.yaml --out DIR`: one episode of the whole coffee task (beans
# into the grinder, the scoop under its spout, grounds into the brewing chamber; models/
# coffee_task.xml, experiments/lab/coffee_task.h) seen by the scene's four ceiling cameras.
# Output: PNGs, frames.csv, episode.mp4, cameras.xml and rig.yaml, as for configs/render_demo.yaml.
# `coffee_task` takes the params of configs/coffee_task.yaml (here its defaults: the ProMPs learned
# from 12 teacher demonstrations); `seed` draws the placements and the start posture.
episode: coffee_task
timestep_s: 0.001
seed: 29
cameras: 0                   # the coffee scene's own cameras (models/cameras.xml)
frame_rate_hz: 30
image:
  width_px: 640
  height_px: 480
output:
  png_every: 15              # every 15th frame (2 per simulated second) from every camera
  video: true
  video_fps: 30              # real time
coffee_task:
  policy: promp
  demos: 12
