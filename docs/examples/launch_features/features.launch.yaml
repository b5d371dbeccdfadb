# The YAML form of features.launch.py (as the XML one, without the event handlers, which
# ROS 2's YAML has no key for).
launch:
  - arg:
      name: arm
      default: left
      description: which arm the messages are about
      choice: [{value: left}, {value: right}]
  - log:
      message: "greeting: $(file-content $(dirname)/greeting.txt)"
  - log:
      message: "side: $(if $(not-equals $(var arm) left) 'not the left arm' 'the left arm')"
  - log:
      message: to the right arm only
      if: "$(not-equals $(var arm) left)"
  - executable:
      cmd: python3 -c "print('worker ran')"
      name: worker
      output: screen
