# The reference hexapod standing on a terrain made from a point cloud: the synthetic survey
# of a rubble field in terrains/ (UTM-like coordinates, recentred), outliers removed (the
# vegetation tufts stand away from the start). Swap the backend with
# --set physics.type=physics.bullet.
robot: ../robots/hexapod.yaml
terrain:
  type: terrain.pointcloud
  params:
    file: ../../terrains/rubble_field.pcd
    resolution: 0.02
    statistic: percentile
    percentile: 90
    outlier_neighbours: 16
physics: {type: physics.ode}
task: {duration: 3, seed: 1}
output: {record_rate: 100}
