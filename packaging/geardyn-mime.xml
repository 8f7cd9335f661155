<?xml version="1.0" encoding="UTF-8"?>
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-geardyn-scenario">
    <comment>geardyn scenario</comment>
    <sub-class-of type="application/toml"/>
    <generic-icon name="geardyn"/>
    <glob pattern="*.geardyn.toml" weight="60"/>
    <!-- Every scenario geardyn writes (a run's scenario.toml, a saved preset) begins so. -->
    <magic priority="60">
      <match type="string" offset="0" value="# geardyn scenario"/>
    </magic>
  </mime-type>
</mime-info>
