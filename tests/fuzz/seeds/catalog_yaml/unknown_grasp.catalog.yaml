robot_radius: 0.25
types: {cup: [pinch], glass: [top], bowl: [side, top]}
grasps:
  side: {right: side_right.gsm.json, left: side_left.gsm.json}
  top: {right: top_right.gsm.json}
