<?xml version="1.0" encoding="UTF-8"?>
<gresources>
  <gresource prefix="/org/umbra/Studio">
    <file preprocess="xml-stripblanks">studio-window.ui</file>
    <file>studio.css</file>
  </gresource>
</gresources>
