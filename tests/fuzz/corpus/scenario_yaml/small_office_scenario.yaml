
name: small_office
seed: 3
target: target_paper.yaml

world:
  type: floor_plan
  image: floor_plan.png
  metres_per_pixel: [0.05, 0.05]   # x, y (Stage-style bitmaps may differ per axis)
  origin: [0.0, 0.0]               # world position of the image's bottom-left corner
  robot_radius: 0.25
  threshold: 128                   # grey below this is wall
  graph: delaunay                  # edges follow A* paths; their length is the travel distance
  seed: 5                          # camera placement and lenses
  nodes:
    - [1.5, 1.5]
    - [1.5, 6.5]
    - [4.5, 6.0]
    - [4.5, 2.0]
    - [8.0, 2.0]
    - [10.5, 6.5]

camera_placement:
  height: [2.0, 2.15]              # lens height, m
  standoff: [1.4, 1.7]             # horizontal distance from the node, m

calibration:
  manoeuvre: rotation
  images: 30

route:
  laps: 2
  visit: all
