# expect: extends :: no scenario file
extends: not_here.yaml
duration: 5.0
