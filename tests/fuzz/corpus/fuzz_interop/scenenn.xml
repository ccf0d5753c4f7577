<annotation>
  <label id="1" nyu_class="chair" text="chair 1"/>
  <label id="2" nyu_class="chair" text="chair 2"/>
  <label id="3" nyu_class="chair" text="chair 3"/>
  <label id="4" nyu_class="chair" text="chair 4"/>
  <label id="5" nyu_class="chair" text="chair 5"/>
</annotation>
