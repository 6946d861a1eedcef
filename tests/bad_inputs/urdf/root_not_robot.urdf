<?xml version="1.0"?>
<model name="q">
  <link name="base_link"/>
</model>
