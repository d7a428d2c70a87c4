# SPDX-License-Identifier: GPL-3.0-or-later
# SPDX-FileCopyrightText: 2026 CG Geometry developers

"""Czech (čeština, locale ``cs_CZ``): every user-facing string of CG Geometry.

The terms are the usual Czech ones of analytic geometry: paprsek,
kulová plocha / koule, sečna, tečna, barycentrické souřadnice, kvadriky, kvaterniony,
aproximace přímky metodou nejmenších čtverců; Blender's own Czech terms otherwise
(síť, stěna, vrchol, editační režim, 3D kurzor). An "Empty" stays "Empty": the object
type has no settled Czech name.

``OPERATOR_LABELS`` (operator names and the texts of operator buttons) are looked
up in the "Operator" context, ``ADDON_CONTEXT_MESSAGES`` in the add-on's own context
(:mod:`.contexts`), ``MESSAGES`` in the default one. Placeholders (``{name}``, ``{t:.9g}``) are kept exactly: the values are
filled in after translation. ``UNCHANGED`` lists the strings that read the same in
Czech (symbols, variable names, the add-on's name), so the coverage test knows they
were not forgotten; they need no entry.
"""

from . import contexts

LOCALE = "cs_CZ"
OPERATOR_CONTEXT = "Operator"  # bpy.app.translations.contexts.operator_default
DEFAULT_CONTEXT = "*"  # bpy.app.translations.contexts.default

# fmt: off
UNCHANGED = frozenset(
    {
        "CG Geometry", "Paraboloid", "Lambert", "Slerp", "Squad", "Cryptomatte", "A", "B", "C", "a", "b", "t", "R²", "λ₂/λ₁", "w, x, y, z",
        "x² + y² + z² = r²", "(x/a)² + (y/b)² + (z/c)² = 1", "(x/a)² + (y/b)² - (z/c)² = 1",
    }
)

OPERATOR_LABELS = {
    "Analytic Sphere": "Analytická koule",
    "Cast Ray": "Vrhnout paprsek",
    "Pick Ray": "Paprsek kliknutím",
    "Quadric": "Kvadrika",
    "Quadric to Mesh": "Kvadrika na síť",
    "Render Analytic Surfaces": "Vykreslit analytické plochy",
    "Barycentric Weights": "Barycentrické váhy",
    "Barycentric Colors": "Barycentrické barvy",
    "Interpolate at Point": "Interpolovat v bodě",
    "Rotate by Quaternion": "Otočit kvaternionem",
    "Slerp Keyframes": "Klíčové snímky slerp",
    "Convert Rotation Mode": "Převést režim rotace",
    "Fit Line": "Proložit přímku",
    "Fit Plane": "Proložit rovinu",
    "Fit Circle": "Proložit kružnici",
    "Fit Sphere": "Proložit kouli",
    "Make Quaternions Continuous": "Spojité kvaterniony",
    "Cast Rays from Mesh": "Vrhnout paprsky ze sítě",
    "Closest Points from Mesh": "Nejbližší body ze sítě",
    # Operator buttons with a text of their own (Blender looks it up in this context).
    "Add Quadric": "Přidat kvadriku",
    "To Mesh": "Na síť",
    "Rotate": "Otočit",
    "Insert Keys": "Vložit klíče",
    "Convert": "Převést",
}

# Looked up in the add-on's own context (``contexts.ADDON``): Blender's dictionary,
# which is read first, gives these words another meaning in the default context.
ADDON_CONTEXT_MESSAGES = {
    "Combined": "Kombinovaný",
    "Origin": "Počátek",
    "Points": "Body",
    "Axis": "Osa",
    "Domain": "Doména",
    "Inside": "Uvnitř",
    "Outside": "Vně",
    "Line": "Přímka",
    "Pass": "Průchod",
    "Root": "Kořen",
    "Roots": "Kořeny",
    "No real roots": "Žádné reálné kořeny",
    "Plane": "Rovina",
    "Circle": "Kružnice",
    "Sphere": "Koule",
    "Shape": "Tvar",
    "Space": "Prostor",
    "Weight": "Váha",
    "Quaternion Rotation": "Rotace kvaterniony",
    "Depth": "Hloubka",
    "Global": "Globální",
    "Local": "Lokální",
    "Normal": "Normála",
    "Object / Point Index": "Index objektu / bodu",
    "Objects": "Objekty",
    "Vertices": "Vrcholy",
    "Ambient Occlusion": "Okolní zastínění",
    "Shadow": "Stíny",
    "Data": "Údaje",
    "Face Centres": "Středy stěn",
    "Elements": "Prvky",
}

# Shared by several tools: poll messages, common words, input checks of the core.
COMMON = {
    "Switch to Object Mode first": "Nejprve přepněte do objektového režimu",
    "Internal error in CG Geometry: {error} (see the console)":
        "Vnitřní chyba v CG Geometry: {error} (podrobnosti v konzoli)",
    "Enter Edit Mode on a mesh first": "Nejprve přejděte do editačního režimu sítě",
    "Select at least one object": "Vyberte alespoň jeden objekt",
    "{name} must be a finite number (not NaN or infinity)":
        "{name} musí být konečné číslo (ne NaN ani nekonečno)",
    "{name} contains {bad} non-finite value(s) (NaN or infinity)":
        "„{name}“ obsahuje nekonečné hodnoty nebo NaN (počet: {bad})",
    "{name} has zero length; give a non-zero vector":
        "„{name}“ má nulovou délku; zadejte nenulový vektor",
    '"{name}" has a non-finite transform (NaN or infinity); fix its location, rotation and '
    "scale (and its parents')":
        "„{name}“ má transformaci s NaN nebo nekonečnem; opravte jeho polohu, rotaci a "
        "měřítko (i u rodičů)",
    "Point": "Bod",
    "Object": "Objekt",
    "Location": "Poloha",
    "Radius": "Poloměr",
    "Direction": "Směr",
    "Normal": "Normála",
    "Angle": "Úhel",
    "Mode": "Režim",
    "Global": "Globální",
    "Local": "Lokální",
    "View": "Pohled",
    "Has Result": "Má výsledek",
    "Has Value": "Má hodnotu",
    "Value": "Hodnota",
    "Last": "Poslední",
}

RAY_CASTING = {
    # Panel, settings and results.
    "Ray Casting": "Vrhání paprsků",
    "Cast rays against analytic sphere Empties and show the last hit.":
        "Vrhat paprsky na analytické kulové Empty a ukázat poslední zásah.",
    "Add analytic CG Geometry objects.": "Přidat analytické objekty CG Geometry.",
    "Last Ray": "Poslední paprsek",
    "Hit": "Zásah",
    "Miss": "Mimo",
    "Surface": "Plocha",
    "Roots": "Kořeny",
    "Sphere": "Koule",
    "Ellipsoid": "Elipsoid",
    "Other": "Jiná",
    "Tangent": "Tečna",
    "Secant": "Sečna",
    "Classification": "Klasifikace",
    "How the line meets the surface, by the sign of the discriminant D":
        "Jak přímka protíná plochu, podle znaménka diskriminantu D",
    "D < 0: the line does not meet the sphere": "D < 0: přímka kulovou plochu neprotíná",
    "D = 0: the line touches the sphere in one point":
        "D = 0: přímka se kulové plochy dotýká v jednom bodě",
    "D > 0: the line crosses the sphere in two points":
        "D > 0: přímka protíná kulovou plochu ve dvou bodech",
    "A sphere Empty whose world matrix is a scaled rotation":
        "Kulový Empty, jehož světová matice je rotace se stejnoměrným měřítkem",
    "A rotated, parented or non-uniformly scaled sphere Empty":
        "Otočený, rodičovsky vázaný nebo nestejnoměrně škálovaný kulový Empty",
    "A quadric Empty (cylinder, cone, paraboloid, hyperboloid, ...)":
        "Empty s kvadrikou (válec, kužel, paraboloid, hyperboloid, …)",
    "Another kind of analytic surface": "Jiný druh analytické plochy",
    "Point Cloud Point": "Bod mračna bodů",
    "A point of a point cloud: a sphere of the point's radius":
        "Bod mračna bodů: koule o poloměru bodu",
    "Point Index": "Index bodu",
    "The point hit, for a point cloud": "Zasažený bod mračna bodů",
    'Point cloud "{name}" has a non-finite {what} (NaN or infinity) at {where}; fix the '
    "point cloud or the modifiers that make it":
        "Mračno bodů „{name}“ má v „{where}“ nekonečnou hodnotu nebo NaN („{what}“); opravte "
        "mračno bodů nebo modifikátory, které ho vytvářejí",
    "The sphere Empty hit": "Zasažený kulový Empty",
    "Ray parameter of the hit": "Parametr t paprsku v bodě zásahu",
    "The real roots t of the line, ascending": "Reálné kořeny t přímky, vzestupně",
    "Selected Only": "Jen vybrané",
    "Cast against the selected sphere Empties only, not all visible ones":
        "Vrhat jen na vybrané kulové Empty, ne na všechny viditelné",
    "Result Objects": "Objekty výsledku",
    'Draw the ray and the hit point as objects in "CG Geometry Results"':
        "Zobrazit paprsek a bod zásahu jako objekty v kolekci „CG Geometry Results“",
    "Miss Length": "Délka při minutí",
    "Length of the ray object drawn when the ray hits nothing":
        "Délka zobrazeného paprsku, který nic nezasáhne",
    # Operators.
    "Add an analytic sphere: an Empty displayed as a sphere, whose size is the radius":
        "Přidat analytickou kouli: Empty zobrazený jako koule, jehož velikost je poloměr",
    "Centre of the sphere": "Střed koule",
    "Radius of the sphere (the Empty's display size)":
        "Poloměr koule (velikost zobrazení Empty)",
    "Cast a ray against the visible sphere and quadric Empties: from the active object "
    "along its −Z axis (or from the 3D cursor), or from the given origin and direction":
        "Vrhnout paprsek na viditelné kulové Empty a kvadriky: z aktivního objektu ve "
        "směru jeho osy −Z (nebo z 3D kurzoru), nebo ze zadaného počátku a směru",
    "Start of the ray (default: the active object's location, or the 3D cursor)":
        "Počátek paprsku (výchozí: poloha aktivního objektu nebo 3D kurzor)",
    "Direction of the ray (default: the active object's or the cursor's −Z axis)":
        "Směr paprsku (výchozí: osa −Z aktivního objektu nebo kurzoru)",
    "Click in the 3D View to cast a ray from the view through the mouse position; Esc or "
    "right-click to finish":
        "Kliknutím do 3D pohledu vrhnete paprsek z pohledu přes polohu myši; Esc nebo "
        "pravé tlačítko nástroj ukončí",
    # Reports and errors.
    'Hit "{name}" ({surface}) at t = {t:.9g}, point {point}, normal {normal}; the line is '
    "{kind}, roots t = {roots}":
        "Zásah „{name}“ ({surface}) v t = {t:.9g}, bod {point}, normála {normal}; přímka "
        "je {kind}, kořeny t = {roots}",
    "Miss: the ray hits none of the {count} analytic surfaces":
        "Mimo: paprsek nezasáhl žádnou z analytických ploch (počet: {count})",
    "Use it in a 3D View": "Použijte ve 3D pohledu",
    "Click to cast a ray": "Kliknutím vrhnete paprsek",
    "Esc / right-click: finish": "Esc / pravé tlačítko: konec",
    '"{name}" ({surface}), t = {t:.4g}': "„{name}“ ({surface}), t = {t:.4g}",
    "No selected sphere Empty or quadric to cast against, nor a point cloud: select one, "
    "or turn off Selected Only":
        "Není vybrán žádný kulový Empty, kvadrika ani mračno bodů, na které by šlo vrhat: "
        "vyberte některý, nebo vypněte Jen vybrané",
    "No visible sphere Empty or quadric to cast against, nor a point cloud: add one with "
    "Add › CG Geometry › Analytic Sphere or Quadric (or an Empty with display type Sphere)":
        "Není vidět žádný kulový Empty, kvadrika ani mračno bodů, na které by šlo vrhat: "
        "přidejte je přes Přidat › CG Geometry › Analytická koule nebo Kvadrika (nebo "
        "Empty se zobrazením Koule)",
    'Sphere Empty "{name}" has a non-finite transform (NaN or infinity); fix its location, '
    "rotation and scale (and its parents')":
        "Kulový Empty „{name}“ má transformaci s NaN nebo nekonečnem; opravte jeho polohu, "
        "rotaci a měřítko (i u rodičů)",
    'Sphere Empty "{name}" has a zero scale on some axis (its world matrix is singular); '
    "give every axis a non-zero scale (check its parents too)":
        "Kulový Empty „{name}“ má v některé ose nulové měřítko (jeho světová matice je "
        "singulární); dejte každé ose nenulové měřítko (zkontrolujte i rodiče)",
    '"{source}" has a non-finite transform (NaN or infinity); fix its location, rotation '
    "and scale, or set the ray origin and direction":
        "„{source}“ má transformaci s NaN nebo nekonečnem; opravte jeho polohu, rotaci a "
        "měřítko, nebo zadejte počátek a směr paprsku",
    '"{source}" has no −Z axis to cast along (zero scale on Z); give it a non-zero scale or '
    "set the ray direction":
        "„{source}“ nemá osu −Z, podél které by šlo vrhat (nulové měřítko v Z); dejte mu "
        "nenulové měřítko, nebo zadejte směr paprsku",
    # The core's checks.
    "ray direction has zero length (1e-06 or less); give a non-zero vector":
        "směr paprsku má nulovou délku (1e-06 nebo méně); zadejte nenulový vektor",
    "{name} has a value of magnitude {value:.3g}, beyond 1e75, the largest the ray solvers "
    "square without overflow; scale the scene down":
        "„{name}“ má hodnotu velikosti {value:.3g}, větší než 1e75, největší, kterou řešiče "
        "paprsků umocní bez přetečení; zmenšete scénu",
    "{name} is NaN; give a number or infinity": "„{name}“ je NaN; zadejte číslo nebo nekonečno",
    "sphere {index} has radius {radius}; the radius must be greater than 1e-06":
        "koule {index} má poloměr {radius}; poloměr musí být větší než 1e-06",
    "transform {index} is not affine (its bottom row is not 0, 0, 0, 1)":
        "transformace {index} není afinní (její poslední řádek není 0, 0, 0, 1)",
    "transform {index} is singular (a zero scale on some axis); give every axis a non-zero "
    "scale":
        "transformace {index} je singulární (nulové měřítko v některé ose); dejte každé ose "
        "nenulové měřítko",
    # Kinds of surfaces and lines, filled into the hit report.
    "sphere": "koule",
    "ellipsoid": "elipsoid",
    "quadric": "kvadrika",
    "point": "bod",
    "secant": "sečna",
    "tangent": "tečna",
    "miss": "mimo",
}

QUADRICS = {
    "Quadric": "Kvadrika",
    "CG Geometry Quadric": "Kvadrika (CG Geometry)",
    "Exact quadric surfaces: add one, edit the active one, make a mesh of it.":
        "Přesné kvadratické plochy: přidat, upravit aktivní, převést na síť.",
    "The quadric settings of the active Empty, in Object properties.":
        "Nastavení kvadriky aktivního Empty ve vlastnostech objektu.",
    "Quadric Surface": "Kvadratická plocha",
    "This Empty is an analytic quadric surface: ray casts and analytic renders hit its "
    "exact surface":
        "Tento Empty je analytická kvadratická plocha: paprsky i analytický render zasahují "
        "její přesný povrch",
    "Add an analytic quadric surface: an Empty whose shape is exact for ray casting and "
    "rendering":
        "Přidat analytickou kvadratickou plochu: Empty, jehož tvar je přesný pro vrhání "
        "paprsků i render",
    "Make a mesh with faces of each selected quadric (its displayed height range), where "
    "the quadric is":
        "Vytvořit síť se stěnami z každé vybrané kvadriky (v jejím zobrazeném rozsahu "
        "výšky), tam, kde kvadrika je",
    "Shape": "Tvar",
    "Which quadric surface": "Která kvadratická plocha",
    "Cylinder": "Válec",
    "Cone": "Kužel",
    "Hyperboloid of One Sheet": "Jednodílný hyperboloid",
    "Hyperboloid of Two Sheets": "Dvoudílný hyperboloid",
    "x² + y² = r², around the local Z axis": "x² + y² = r², kolem lokální osy Z",
    "x² + y² = (r z)²: a double cone, apex at the origin":
        "x² + y² = (r z)²: dvojitý kužel s vrcholem v počátku",
    "(x/a)² + (y/b)² = z, opening up +Z": "(x/a)² + (y/b)² = z, otevřený směrem +Z",
    "(z/c)² - (x/a)² - (y/b)² = 1, vertices at z = ±c":
        "(z/c)² - (x/a)² - (y/b)² = 1, vrcholy v z = ±c",
    "Radius (sphere, cylinder); radius at height 1 (cone)":
        "Poloměr (koule, válec); poloměr ve výšce 1 (kužel)",
    "Semi-Axes": "Poloosy",
    "Semi-axes a, b, c along local X, Y, Z (for the paraboloid: its radii at height 1 "
    "along X and Y)":
        "Poloosy a, b, c podél lokálních os X, Y, Z (u paraboloidu: jeho poloměry ve "
        "výšce 1 podél X a Y)",
    "Clip Height": "Oříznout výšku",
    "Keep only the part with Z Min ≤ z ≤ Z Max in the Empty's local frame (otherwise open "
    "shapes extend to infinity; the range is then only the preview's)":
        "Ponechat jen část se Z min ≤ z ≤ Z max v lokální soustavě Empty (jinak otevřené "
        "tvary sahají do nekonečna a rozsah platí jen pro náhled)",
    "Z Min": "Z min",
    "Z Max": "Z max",
    "Lower end of the height range (local Z)": "Dolní mez rozsahu výšky (lokální Z)",
    "Upper end of the height range (local Z)": "Horní mez rozsahu výšky (lokální Z)",
    "Segments": "Segmenty",
    "Rings": "Prstence",
    "Vertices around the axis": "Počet vrcholů kolem osy",
    "Bands along the axis (per connected piece)": "Počet pásů podél osy (na každou souvislou část)",
    "Preview resolution around the axis": "Rozlišení náhledu kolem osy",
    "Preview resolution along the axis (per connected piece)":
        "Rozlišení náhledu podél osy (na každou souvislou část)",
    "Shade Smooth": "Hladké stínování",
    "Preview": "Náhled",
    "Make an Empty active to edit its quadric": "Aktivujte Empty, chcete-li upravit jeho kvadriku",
    "Made {count} mesh(es) from quadrics": "Z kvadrik vytvořeno sítí: {count}",
    "Select a quadric Empty (Add › CG Geometry › Quadric)":
        "Vyberte Empty s kvadrikou (Přidat › CG Geometry › Kvadrika)",
    'Quadric "{name}": {problem}': "Kvadrika „{name}“: {problem}",
    "only the standard quadric shapes can be made into a mesh":
        "na síť lze převést jen standardní tvary kvadrik",
    "a mesh needs at least 3 segments and 1 ring, not {segments} and {rings}":
        "síť potřebuje alespoň 3 segmenty a 1 prstenec, ne {segments} a {rings}",
    "an unbounded quadric needs a height range to be made into a mesh":
        "neomezená kvadrika potřebuje pro převod na síť rozsah výšky",
    "the height range contains no part of the surface": "v rozsahu výšky neleží žádná část plochy",
    "{name} is not a finite number": "„{name}“ není konečné číslo",
    "{name} must be positive (greater than 1e-06), not {value}":
        "„{name}“ musí být kladné (větší než 1e-06), ne {value}",
    "the height range is empty: z min ({z_min}) must be below z max ({z_max}) by more "
    "than 1e-06":
        "rozsah výšky je prázdný: z min ({z_min}) musí být menší než z max ({z_max}) o více "
        "než 1e-06",
    "the quadric's matrix describes no surface (no x, y, z terms)":
        "matice kvadriky nepopisuje žádnou plochu (chybí členy s x, y, z)",
    "{name} must be affine (last row 0, 0, 0, 1)":
        "„{name}“ musí být afinní (poslední řádek 0, 0, 0, 1)",
    "the quadric's transform is not invertible (a zero or near-zero scale)":
        "transformace kvadriky není invertovatelná (nulové nebo téměř nulové měřítko)",
}

RENDER = {
    "Analytic Render": "Analytický render",
    "Render the analytic surfaces from the scene camera, one exact ray per pixel.":
        "Vykreslit analytické plochy z kamery scény, jeden přesný paprsek na pixel.",
    "Render the analytic surfaces (sphere Empties, ellipsoids, quadrics, point clouds) from "
    'the scene camera into the image "CG Geometry Render"; Esc cancels':
        "Vykreslit analytické plochy (kulové Empty, elipsoidy, kvadriky, mračna bodů) z "
        "kamery scény do obrázku „CG Geometry Render“; Esc vykreslování zruší",
    "What the image shows of each pixel's hit": "Co obrázek ukazuje ze zásahu v každém pixelu",
    "Diffuse shading with a light at the camera": "Difuzní stínování se světlem v místě kamery",
    "Distance from the camera: bright near, dark far":
        "Vzdálenost od kamery: blízko světlé, daleko tmavé",
    "World-space surface normal as colour, (n + 1) / 2":
        "Normála plochy ve světových souřadnicích jako barva, (n + 1) / 2",
    "A false colour per object (per point for point clouds)":
        "Nepravá barva pro každý objekt (u mračen bodů pro každý bod)",
    "Image": "Obrázek",
    "The image last rendered": "Naposledy vykreslený obrázek",
    "Width": "Šířka",
    "Height": "Výška",
    "Size": "Velikost",
    "Pixels Hit": "Zasažené pixely",
    "Surfaces": "Plochy",
    "Time": "Čas",
    "The scene has no camera: add a camera and make it the active camera (Scene "
    "Properties › Camera)":
        "Scéna nemá kameru: přidejte kameru a nastavte ji jako aktivní (Vlastnosti scény "
        "› Kamera)",
    'The scene camera "{name}" is not a camera object; make a camera the scene camera':
        "Kamera scény „{name}“ není objekt typu kamera; jako kameru scény nastavte kameru",
    'The camera "{name}" is panoramic; only perspective and orthographic cameras can '
    "render analytic surfaces":
        "Kamera „{name}“ je panoramatická; analytické plochy umí vykreslit jen perspektivní "
        "a ortografická kamera",
    'Rendered {width} × {height} pixels ({render_pass}) in {seconds:.2f} s on the {backend} '
    'backend: {hit} hit; see the image "{image}"':
        "Vykresleno {width} × {height} pixelů ({render_pass}) za {seconds:.2f} s výpočtem "
        "{backend}, zasaženo: {hit}; výsledek je v obrázku „{image}“",
    "Render cancelled; the image was not changed": "Vykreslování zrušeno; obrázek se nezměnil",
    "the camera clips from {start} to {end}; give 0 <= clip start < clip end":
        "kamera ořezává od {start} do {end}; zadejte 0 <= začátek ořezu < konec ořezu",
    "the camera has a zero scale; give every axis a scale":
        "kamera má nulové měřítko; dejte každé ose nenulové měřítko",
    "the render size is {width} × {height} pixels; it needs at least one pixel":
        "velikost renderu je {width} × {height} pixelů; potřebuje alespoň jeden pixel",
    "the camera's lens, sensor, orthographic scale and pixel aspect must be positive":
        "ohnisko, snímač, ortografické měřítko a poměr stran pixelu kamery musí být kladné",
}

BARYCENTRIC = {
    "Barycentric": "Barycentrické souřadnice",
    "Barycentric weights of a point on the selected faces.":
        "Barycentrické váhy bodu na vybraných stěnách.",
    "Barycentric weights of the 3D cursor (or a point) on every selected face, the point "
    "projected onto each face":
        "Barycentrické váhy 3D kurzoru (nebo bodu) na každé vybrané stěně; bod se promítne "
        "do roviny každé stěny",
    "Interpolate an attribute (UV map, color, float or vector) at the query point on the "
    "active face with its barycentric weights":
        "Interpolovat atribut (UV mapu, barvu, číslo nebo vektor) v dotazovaném bodě na "
        "aktivní stěně pomocí jeho barycentrických vah",
    'Color the corners of each triangle of the selected faces red, green and blue '
    '(attribute "barycentric"), so the shading shows the barycentric weights':
        "Obarvit rohy každého trojúhelníku vybraných stěn červeně, zeleně a modře (atribut "
        "„barycentric“), takže stínování ukazuje barycentrické váhy",
    # Settings.
    "Query Point": "Dotazovaný bod",
    "3D Cursor": "3D kurzor",
    "The 3D cursor's location (world space)": "Poloha 3D kurzoru (ve světových souřadnicích)",
    "The point given below (world space)": "Bod zadaný níže (ve světových souřadnicích)",
    "World-space query point": "Dotazovaný bod ve světových souřadnicích",
    "Inside Tolerance": "Tolerance uvnitř",
    "How far outside a face a point may be and still count as inside it, as a fraction of "
    "the face's height (triangles) or longest edge (polygons)":
        "Jak daleko vně stěny smí bod ležet, aby se ještě počítal jako uvnitř; jako podíl "
        "výšky stěny (trojúhelníky) nebo nejdelší hrany (mnohoúhelníky)",
    "Attribute": "Atribut",
    "Name of the attribute to interpolate": "Název atributu k interpolaci",
    "The attribute to interpolate at the query point": "Atribut k interpolaci v dotazovaném bodě",
    "Color Type": "Typ barvy",
    "Float": "Plovoucí čárka",
    "Byte": "Bajt",
    "32-bit float color per face corner": "32bitová barva v plovoucí čárce pro každý roh stěny",
    "8-bit color per face corner (smaller, slower to write)":
        "8bitová barva pro každý roh stěny (menší, pomalejší zápis)",
    "Show in Viewport": "Zobrazit v pohledu",
    "Switch the 3D Views to Solid shading colored by the attribute":
        "Přepnout 3D pohledy na plné stínování obarvené podle atributu",
    "Overlay": "Překryv",
    "Write the weights next to the corners and mark the projected points":
        "Vypsat váhy u rohů a označit promítnuté body",
    # Results.
    "Vertex": "Vrchol",
    "Position": "Poloha",
    "Face": "Stěna",
    "Faces": "Stěny",
    "Corners": "Rohy",
    "Distance to Plane": "Vzdálenost od roviny",
    "Projected Point": "Promítnutý bod",
    "Active Face": "Aktivní stěna",
    "Nearest Face": "Nejbližší stěna",
    "The face shown first is the mesh's active face": "První zobrazená stěna je aktivní stěna sítě",
    "Faces with weights": "Stěny s vahami",
    "Containing": "Obsahující",
    "Faces containing it": "Stěny, které bod obsahují",
    "Contain Point": "Obsahují bod",
    "Zero Area": "Nulový obsah",
    "Zero Area, Skipped": "Nulový obsah, vynecháno",
    "Selected faces skipped for having zero area": "Vybrané stěny vynechané kvůli nulovému obsahu",
    "More Corners": "Další rohy",
    "More Faces": "Další stěny",
    "Other Selected Faces": "Další vybrané stěny",
    "Data Type": "Datový typ",
    "Components": "Složky",
    "Enter Edit Mode and select faces": "Přejděte do editačního režimu a vyberte stěny",
    "Outside the face: extrapolated": "Mimo stěnu: extrapolováno",
    # Reports and errors.
    "No face is selected; select faces in Edit Mode first":
        "Není vybrána žádná stěna; nejprve vyberte stěny v editačním režimu",
    "All {count} selected face(s) have zero area, so no weights exist; select faces with "
    "area":
        "Všechny vybrané stěny (počet: {count}) mají nulový obsah, takže váhy neexistují; "
        "vyberte stěny s nenulovým obsahem",
    "Weights on {count} face(s); {inside} contain the projected point":
        "Váhy na stěnách: {count}; promítnutý bod obsahuje: {inside}",
    "Skipped {count} selected face(s) with zero area":
        "Vynechány vybrané stěny s nulovým obsahem: {count}",
    "Choose the attribute to interpolate": "Zvolte atribut k interpolaci",
    "'{attribute}' at the query point on face {face} of '{object}': {value}":
        "„{attribute}“ v dotazovaném bodě na stěně {face} objektu „{object}“: {value}",
    "The query point projects outside the face, so the value is extrapolated":
        "Dotazovaný bod se promítá mimo stěnu, hodnota je tedy extrapolována",
    "Colored {faces} face(s), {triangles} triangle(s), on {meshes} mesh(es)":
        "Obarveno stěn: {faces}, trojúhelníků: {triangles}, sítí: {meshes}",
    "The mesh '{mesh}' already has an attribute '{name}' ({data_type} on {domain}); rename "
    "or remove it first":
        "Síť „{mesh}“ už má atribut „{name}“ ({data_type} v doméně {domain}); nejprve ho "
        "přejmenujte nebo odstraňte",
    "The mesh '{mesh}' has no attribute named '{name}'; pick one it has":
        "Síť „{mesh}“ nemá atribut „{name}“; zvolte některý, který má",
    "The attribute '{name}' is stored on the {domain} domain; only point, face corner and "
    "face attributes can be interpolated on a face":
        "Atribut „{name}“ je uložen v doméně {domain}; na stěně lze interpolovat jen "
        "atributy bodů, rohů stěn a stěn",
    "The attribute '{name}' holds {data_type} values, which cannot be interpolated; pick a "
    "float, vector, UV or color attribute":
        "Atribut „{name}“ obsahuje hodnoty typu {data_type}, které nelze interpolovat; "
        "zvolte číselný, vektorový, UV nebo barevný atribut",
    # The core's checks.
    "The 2D barycentric formula divides by zero: the triangle's projection onto the XY "
    "plane is a line (use the 3D weights for triangles in any orientation)":
        "2D vzorec barycentrických souřadnic dělí nulou: průmět trojúhelníku do roviny XY je "
        "úsečka (pro trojúhelníky v libovolné poloze použijte 3D váhy)",
    "The {kind} has zero area (its corners are collinear or coincide)":
        "Útvar „{kind}“ má nulový obsah (jeho rohy leží na přímce nebo splývají)",
    "{count} of {total} {kind}s have zero area (their corners are collinear or coincide)":
        "{count} z {total} útvarů „{kind}“ má nulový obsah (rohy leží na přímce nebo "
        "splývají)",
    "A polygon needs at least 3 corners, not {count}":
        "Mnohoúhelník potřebuje alespoň 3 rohy, ne {count}",
    "{count} triangle(s) cannot get one red, one green and one blue corner":
        "Trojúhelníkům nelze dát po jednom červeném, zeleném a modrém rohu (počet: {count})",
}

QUATERNION = {
    "Quaternion": "Kvaternion",
    "The active object's rotation as a quaternion, and the quaternion tools.":
        "Rotace aktivního objektu jako kvaternion a nástroje pro kvaterniony.",
    "Rotate by exact quaternions, slerp keyframes, convert rotation modes.":
        "Otáčet přesnými kvaterniony, klíčové snímky slerp, převod režimů rotace.",
    "Rotate the selected objects by an exact quaternion (axis and angle, or w, x, y, z) "
    "about a pivot, whatever their rotation mode":
        "Otočit vybrané objekty o přesný kvaternion (osa a úhel, nebo w, x, y, z) kolem "
        "středu otáčení, v libovolném režimu rotace",
    "Animate the active object's rotation by slerp from its current orientation to a "
    "target, with quaternion keyframes":
        "Animovat rotaci aktivního objektu sférickou lineární interpolací (slerp) z jeho "
        "současné orientace do cílové, pomocí klíčových snímků kvaternionu",
    "Convert the selected objects to another rotation mode without changing their "
    "orientation, including their rotation keyframes":
        "Převést vybrané objekty na jiný režim rotace beze změny jejich orientace, včetně "
        "klíčových snímků rotace",
    # Rotate.
    "Rotation": "Rotace",
    "How it is given": "Jak je zadána",
    "Axis and Angle": "Osa a úhel",
    "Rotate by an angle about an axis": "Otočit o úhel kolem osy",
    "Rotate by a quaternion (w, x, y, z); it is normalised":
        "Otočit kvaternionem (w, x, y, z); znormuje se",
    "Rotation axis": "Osa rotace",
    "Rotation angle": "Úhel rotace",
    "Rotation as (w, x, y, z)": "Rotace jako (w, x, y, z)",
    "Orientation": "Orientace",
    "Axes the rotation is given in": "Osy, ve kterých je rotace zadána",
    "The axis is in world coordinates": "Osa je ve světových souřadnicích",
    "The axis is in each object's own (world-space) axes":
        "Osa je ve vlastních osách každého objektu (ve světovém prostoru)",
    "The axis is in the 3D View's axes (X right, Y up, Z towards you)":
        "Osa je v osách 3D pohledu (X doprava, Y nahoru, Z k vám)",
    "Pivot": "Střed otáčení",
    "Point the objects turn about": "Bod, kolem kterého se objekty otáčejí",
    "Individual Origins": "Vlastní počátky",
    "Each object turns about its own origin": "Každý objekt se otáčí kolem svého počátku",
    "Median Point": "Střední bod",
    "About the mean of the selected objects' origins": "Kolem průměru počátků vybraných objektů",
    "About the 3D cursor": "Kolem 3D kurzoru",
    "Active Object": "Aktivní objekt",
    "About the active object's origin": "Kolem počátku aktivního objektu",
    "Quaternion Mode": "Režim kvaternionu",
    "Set the rotated objects' rotation mode to Quaternion (otherwise each keeps its mode)":
        "Nastavit otáčeným objektům režim rotace Kvaternion (jinak si každý ponechá svůj)",
    "The rotation is NaN or infinite": "Rotace je NaN nebo nekonečná",
    "Rotate Selected": "Otočit vybrané",
    # Slerp.
    "Slerp Active Object": "Slerp aktivního objektu",
    "Target": "Cíl",
    "Where the motion ends": "Kde pohyb končí",
    "End at another object's world orientation": "Skončit ve světové orientaci jiného objektu",
    "End at a given value of the rotation channel (w, x, y, z)":
        "Skončit v zadané hodnotě kanálu rotace (w, x, y, z)",
    "Target Object": "Cílový objekt",
    "Object whose world orientation to reach (empty: the other selected object)":
        "Objekt, jehož světové orientace se má dosáhnout (prázdné: druhý vybraný objekt)",
    "Object whose orientation to reach": "Objekt, jehož orientace se má dosáhnout",
    "Final rotation channel value (w, x, y, z)": "Koncová hodnota kanálu rotace (w, x, y, z)",
    "Start": "Začátek",
    "End": "Konec",
    "First frame": "První snímek",
    "Last frame": "Poslední snímek",
    "Keys": "Klíče",
    "Which keys to insert": "Které klíče vložit",
    "Every Frame": "Každý snímek",
    "A key on every frame, computed by slerp: the animation is a true slerp":
        "Klíč na každém snímku, spočtený slerpem: animace je skutečný slerp",
    "Two Keys": "Dva klíče",
    "Keys at the two ends only: Blender then interpolates the four components (not a slerp)":
        "Klíče jen na obou koncích: Blender pak interpoluje čtyři složky (to není slerp)",
    "Deviation": "Odchylka",
    "Largest angle between Blender's interpolation of the keys and the slerp":
        "Největší úhel mezi interpolací klíčů v Blenderu a slerpem",
    "At Frame": "Ve snímku",
    "Frame of the largest deviation": "Snímek největší odchylky",
    "Object last animated": "Naposledy animovaný objekt",
    "Max Deviation": "Největší odchylka",
    # Convert.
    "Convert Rotation Mode": "Převést režim rotace",
    "Rotation mode to convert to": "Cílový režim rotace",
    "Quaternion (WXYZ)": "Kvaternion (WXYZ)",
    "No gimbal lock": "Bez blokace kardanu (gimbal lock)",
    "XYZ Euler": "Eulerovy úhly XYZ",
    "XZY Euler": "Eulerovy úhly XZY",
    "YXZ Euler": "Eulerovy úhly YXZ",
    "YZX Euler": "Eulerovy úhly YZX",
    "ZXY Euler": "Eulerovy úhly ZXY",
    "ZYX Euler": "Eulerovy úhly ZYX",
    "X first, then Y, then Z": "Nejprve X, pak Y, pak Z",
    "X first, then Z, then Y": "Nejprve X, pak Z, pak Y",
    "Y first, then X, then Z": "Nejprve Y, pak X, pak Z",
    "Y first, then Z, then X": "Nejprve Y, pak Z, pak X",
    "Z first, then X, then Y": "Nejprve Z, pak X, pak Y",
    "Z first, then Y, then X": "Nejprve Z, pak Y, pak X",
    "Axis Angle": "Osa a úhel",
    "Angle about an axis (W = angle)": "Úhel kolem osy (W = úhel)",
    # Reports and errors.
    "Select at least one (editable) object to rotate":
        "Vyberte alespoň jeden (upravitelný) objekt k otočení",
    "Nothing was rotated: {locked} object(s) have locked channels the rotation would change, "
    "{carried} move with a selected parent, {zero} have zero scale":
        "Nic nebylo otočeno: zamčené kanály, které by rotace změnila: {locked}; pohybují se "
        "s vybraným rodičem: {carried}; nulové měřítko: {zero}",
    "No 3D View here to take the view axes from: rotated in global axes instead":
        "Zde není 3D pohled, ze kterého by šlo vzít osy pohledu: otočeno v globálních osách",
    "There is no active object to turn about; make one active":
        "Není žádný aktivní objekt, kolem kterého by šlo otáčet; aktivujte některý",
    "Skipped {count} object(s) whose locked channels the rotation would change: {names}":
        "Vynechány objekty se zamčenými kanály, které by rotace změnila ({count}): {names}",
    "Skipped {count} parented object(s) with a zero scale: {names}":
        "Vynechány objekty s rodičem a nulovým měřítkem ({count}): {names}",
    "{count} object(s) have a non-uniformly scaled parent: they get the nearest rotation, "
    "which cannot match exactly ({names})":
        "Objekty s nestejnoměrně škálovaným rodičem ({count}) dostanou nejbližší rotaci, "
        "která nemůže přesně odpovídat ({names})",
    "Rotated {count} object(s) by {angle:.6g}°; {carried} moved with their parent":
        "Otočeno objektů: {count}, o {angle:.6g}°; s rodičem se pohnulo: {carried}",
    "Make the object to animate active": "Aktivujte objekt, který se má animovat",
    "Make the (editable) object to animate active":
        "Aktivujte (upravitelný) objekt, který se má animovat",
    "The end frame ({end}) must come after the start frame ({start})":
        "Koncový snímek ({end}) musí následovat po počátečním ({start})",
    "{name} now uses Quaternion mode; its keys on {channel} no longer apply (Convert "
    "Rotation Mode first keeps such animation)":
        "{name} nyní používá režim Kvaternion; jeho klíče na {channel} už neplatí (Převést "
        "režim rotace předem takovou animaci zachová)",
    "Keyed {name} from frame {start} to {end} ({count} keys, {removed} old keys replaced); "
    "largest deviation from slerp {deviation:.4g}° at frame {frame:.4g}":
        "Klíče pro {name} od snímku {start} do {end} (klíčů: {count}, nahrazeno starých: "
        "{removed}); největší odchylka od slerpu {deviation:.4g}° ve snímku {frame:.4g}",
    "There is no object '{name}' in this scene to take the orientation from":
        "V této scéně není objekt „{name}“, ze kterého by šlo vzít orientaci",
    "Choose the target object, or select exactly one object besides the active one "
    "({count} selected)":
        "Zvolte cílový objekt, nebo vyberte kromě aktivního právě jeden další objekt "
        "(vybráno: {count})",
    "The target must be another object than the animated one":
        "Cílem musí být jiný objekt než ten animovaný",
    "Select at least one (editable) object to convert":
        "Vyberte alespoň jeden (upravitelný) objekt k převodu",
    "All selected objects already use {mode}": "Všechny vybrané objekty už používají {mode}",
    "Converted {count} object(s) to {mode} ({keyed} with rotation keys, re-keyed); {same} "
    "already used it":
        "Převedeno objektů na {mode}: {count} (s klíči rotace, nově zaklíčováno: {keyed}); "
        "už ho používalo: {same}",
    # The core's checks.
    "{name} is a zero quaternion and has no inverse":
        "„{name}“ je nulový kvaternion a nemá inverzi",
    "{name} is a zero quaternion, which is no rotation; give a non-zero (w, x, y, z)":
        "„{name}“ je nulový kvaternion, který není rotací; zadejte nenulové (w, x, y, z)",
    "{name} is not a rotation matrix (orthonormal with determinant +1)":
        "„{name}“ není matice rotace (ortonormální s determinantem +1)",
}

LINE_FIT = {
    "Fit": "Proložení",
    "Least-squares lines, planes, circles and spheres through selected points.":
        "Přímky, roviny, kružnice a koule metodou nejmenších čtverců vybranými body.",
    "Fit a least-squares line to the selected vertices (Edit Mode) or to the origins of the "
    "selected objects (Object Mode)":
        "Proložit přímku metodou nejmenších čtverců vybranými vrcholy (editační režim) nebo "
        "počátky vybraných objektů (objektový režim)",
    "Method": "Metoda",
    "How to fit": "Jak prokládat",
    "Orthogonal 3D": "Ortogonální 3D",
    "Total least squares: the line through the centroid that minimises the perpendicular "
    "distances in 3D":
        "Úplná metoda nejmenších čtverců: přímka těžištěm, která minimalizuje kolmé "
        "vzdálenosti ve 3D",
    "Least Squares y = ax + b": "Nejmenší čtverce y = ax + b",
    "Ordinary least squares in a coordinate plane: minimises the vertical distances":
        "Obyčejná metoda nejmenších čtverců v souřadnicové rovině: minimalizuje svislé "
        "vzdálenosti",
    "Plane of y = a x + b": "Rovina přímky y = a x + b",
    "Fit y = a x + b in the XY plane": "Proložit y = a x + b v rovině XY",
    "Fit z = a x + b in the XZ plane": "Proložit z = a x + b v rovině XZ",
    "Fit z = a y + b in the YZ plane": "Proložit z = a y + b v rovině YZ",
    "Space of the plane": "Prostor roviny",
    "The plane's axes are the world axes": "Osy roviny jsou osy světa",
    "The plane's axes are the active object's local axes":
        "Osy roviny jsou lokální osy aktivního objektu",
    "Residual Edges": "Hrany reziduí",
    "Add an edge from each point to the line (its residual)":
        "Přidat hranu z každého bodu k přímce (jeho reziduum)",
    # Results.
    "Last Fit": "Poslední proložení",
    "Equation": "Rovnice",
    "Vertices": "Vrcholy",
    "Object Origins": "Počátky objektů",
    "The selected vertices of the meshes in Edit Mode": "Vybrané vrcholy sítí v editačním režimu",
    "The origins of the selected objects": "Počátky vybraných objektů",
    "Slope of y = a x + b": "Směrnice přímky y = a x + b",
    "Intercept of y = a x + b": "Úsek přímky y = a x + b na ose y",
    "Angle of the line to the plane's x axis, in degrees": "Úhel přímky s osou x roviny, ve stupních",
    "Coefficient of determination": "Koeficient determinace",
    "Ratio of the two largest eigenvalues: 0 for collinear points, 1 when the points prefer "
    "no direction":
        "Poměr dvou největších vlastních čísel: 0 pro body na přímce, 1, když body žádný "
        "směr neupřednostňují",
    "A point of the line (world space)": "Bod přímky (ve světových souřadnicích)",
    "Unit direction (world space)": "Jednotkový směr (ve světových souřadnicích)",
    "RMS Residual": "Střední kvadratické reziduum",
    "Max Residual": "Největší reziduum",
    # Reports and errors.
    "Use Object Mode, or Edit Mode on meshes": "Použijte objektový režim, nebo editační režim sítí",
    "Take '{name}' out of Edit Mode first: a result being edited cannot be replaced":
        "Nejprve ukončete editační režim objektu „{name}“: upravovaný výsledek nelze nahradit",
    "Select at least 2 vertices to fit a line ({count} selected)":
        "Pro proložení přímky vyberte alespoň 2 vrcholy (vybráno: {count})",
    "Select at least 2 objects to fit a line through their origins ({count} selected)":
        "Pro proložení přímky jejich počátky vyberte alespoň 2 objekty (vybráno: {count})",
    "Fitted a line to {count} points: {equation} (RMS residual {rms:.4g})":
        "Přímka proložena body (počet: {count}): {equation} (střední kvadratické reziduum "
        "{rms:.4g})",
    "The direction is poorly defined (λ₂/λ₁ = {ratio:.3f}): the points do not follow a line":
        "Směr je špatně určen (λ₂/λ₁ = {ratio:.3f}): body neleží podél přímky",
    "Local space needs an active object; make one active first":
        "Lokální prostor potřebuje aktivní objekt; nejprve některý aktivujte",
    "The active object '{name}' has a non-finite transform (NaN or infinity), so it has no "
    "local space":
        "Aktivní objekt „{name}“ má transformaci s NaN nebo nekonečnem, takže nemá lokální "
        "prostor",
    "The active object '{name}' has a zero scale, so it has no local space":
        "Aktivní objekt „{name}“ má nulové měřítko, takže nemá lokální prostor",
    # The core's checks.
    "All {count} points have the same x = {x:.6g}: the line is vertical, which y = a x + b "
    "cannot represent; use the orthogonal fit instead":
        "Všechny body (počet: {count}) mají stejné x = {x:.6g}: přímka je svislá, a tu "
        "y = a x + b nevyjádří; použijte ortogonální proložení",
    "All {count} points coincide at ({x:.6g}, {y:.6g}, {z:.6g}): a line needs at least 2 "
    "distinct points":
        "Všechny body (počet: {count}) splývají v ({x:.6g}, {y:.6g}, {z:.6g}): přímka "
        "potřebuje alespoň 2 různé body",
    "A line fit needs at least 2 points; got {count}":
        "Proložení přímky potřebuje alespoň 2 body; zadáno: {count}",
    "The points are spread too far apart to fit in double precision (overflow)":
        "Body jsou od sebe příliš daleko na výpočet ve dvojité přesnosti (přetečení)",
}

# The plane, circle and sphere fits (addon/ops/fit.py, scene/fits.py, geometry/fitting.py).
SHAPE_FIT = {
    "Fit a least-squares plane to the selected vertices (Edit Mode) or to the origins of "
    "the selected objects (Object Mode)":
        "Proložit rovinu metodou nejmenších čtverců vybranými vrcholy (editační režim) nebo "
        "počátky vybraných objektů (objektový režim)",
    "Fit a least-squares circle to the selected vertices (Edit Mode) or to the origins of "
    "the selected objects (Object Mode)":
        "Proložit kružnici metodou nejmenších čtverců vybranými vrcholy (editační režim) "
        "nebo počátky vybraných objektů (objektový režim)",
    "Fit a least-squares sphere to the selected vertices (Edit Mode) or to the origins of "
    "the selected objects (Object Mode): an analytic sphere Empty that ray casting uses":
        "Proložit kouli metodou nejmenších čtverců vybranými vrcholy (editační režim) nebo "
        "počátky vybraných objektů (objektový režim): analytický kulový Empty, se kterým "
        "počítá vrhání paprsků",
    "Robust": "Robustní",
    "Ignore outliers: RANSAC (fixed seed) finds the inliers, which are then fitted by "
    "least squares":
        "Ignorovat odlehlé body: RANSAC (s pevným semínkem) najde vyhovující body a ty se "
        "proloží metodou nejmenších čtverců",
    "Inlier Threshold": "Práh vyhovujících bodů",
    "Robust fit: the largest distance of an inlier to the shape (0: estimated from the "
    "points)":
        "Robustní proložení: největší vzdálenost vyhovujícího bodu od tvaru (0: odhadne se "
        "z bodů)",
    "Inliers": "Vyhovující body",
    "A least-squares plane": "Rovina metodou nejmenších čtverců",
    "A least-squares circle": "Kružnice metodou nejmenších čtverců",
    "A least-squares sphere": "Koule metodou nejmenších čtverců",
    "Centre": "Střed",
    "Point of the plane, centre of the circle or sphere (world space)":
        "Bod roviny, střed kružnice nebo koule (světový prostor)",
    "Unit normal (world space)": "Jednotková normála (světový prostor)",
    "Last Shape Fit": "Poslední proložený tvar",
    "Fitted a plane to {count} points: {equation} (RMS distance {rms:.4g})":
        "Rovina proložena body (počet: {count}): {equation} (střední kvadratická "
        "vzdálenost {rms:.4g})",
    "Fitted a circle to {count} points: centre {centre}, normal {normal}, radius "
    "{radius:.6g} (RMS residual {rms:.4g})":
        "Kružnice proložena body (počet: {count}): střed {centre}, normála {normal}, "
        "poloměr {radius:.6g} (střední kvadratické reziduum {rms:.4g})",
    "Fitted a sphere to {count} points: centre {centre}, radius {radius:.6g} (RMS "
    "residual {rms:.4g})":
        "Koule proložena body (počet: {count}): střed {centre}, poloměr {radius:.6g} "
        "(střední kvadratické reziduum {rms:.4g})",
    "Robust fit: {inliers} of {total} points are inliers (within {threshold:.4g})":
        "Robustní proložení: vyhovujících bodů {inliers} z {total} (do vzdálenosti "
        "{threshold:.4g})",
    "Select at least 3 vertices to fit a plane ({count} selected)":
        "Pro proložení roviny vyberte alespoň 3 vrcholy (vybráno: {count})",
    "Select at least 3 objects to fit a plane through their origins ({count} selected)":
        "Pro proložení roviny jejich počátky vyberte alespoň 3 objekty (vybráno: {count})",
    "Select at least 3 vertices to fit a circle ({count} selected)":
        "Pro proložení kružnice vyberte alespoň 3 vrcholy (vybráno: {count})",
    "Select at least 3 objects to fit a circle through their origins ({count} selected)":
        "Pro proložení kružnice jejich počátky vyberte alespoň 3 objekty (vybráno: {count})",
    "Select at least 4 vertices to fit a sphere ({count} selected)":
        "Pro proložení koule vyberte alespoň 4 vrcholy (vybráno: {count})",
    "Select at least 4 objects to fit a sphere through their origins ({count} selected)":
        "Pro proložení koule jejich počátky vyberte alespoň 4 objekty (vybráno: {count})",
    "A plane fit needs at least 3 points; got {count}":
        "Proložení roviny potřebuje alespoň 3 body; zadáno: {count}",
    "A circle fit needs at least 3 points; got {count}":
        "Proložení kružnice potřebuje alespoň 3 body; zadáno: {count}",
    "A sphere fit needs at least 4 points; got {count}":
        "Proložení koule potřebuje alespoň 4 body; zadáno: {count}",
    "All {count} points coincide at ({x:.6g}, {y:.6g}, {z:.6g}): a plane needs 3 points "
    "not on a line":
        "Všechny body (počet: {count}) splývají v ({x:.6g}, {y:.6g}, {z:.6g}): rovina "
        "potřebuje 3 body, které neleží na přímce",
    "All {count} points coincide at ({x:.6g}, {y:.6g}, {z:.6g}): a circle needs 3 points "
    "not on a line":
        "Všechny body (počet: {count}) splývají v ({x:.6g}, {y:.6g}, {z:.6g}): kružnice "
        "potřebuje 3 body, které neleží na přímce",
    "All {count} points coincide at ({x:.6g}, {y:.6g}, {z:.6g}): a sphere needs 4 points "
    "not in a plane":
        "Všechny body (počet: {count}) splývají v ({x:.6g}, {y:.6g}, {z:.6g}): koule "
        "potřebuje 4 body, které neleží v rovině",
    "The {count} points are collinear: they do not determine a plane":
        "Body (počet: {count}) leží na přímce: rovinu neurčují",
    "The {count} points are collinear: they do not determine a circle":
        "Body (počet: {count}) leží na přímce: kružnici neurčují",
    "The {count} points are collinear: they do not determine a sphere":
        "Body (počet: {count}) leží na přímce: kouli neurčují",
    "The {count} points are coplanar: they do not determine a sphere":
        "Body (počet: {count}) leží v rovině: kouli neurčují",
    "The points do not determine a circle": "Body neurčují kružnici",
    "The points do not determine a sphere": "Body neurčují kouli",
}

# Quaternion keys: continuity and squad (ops/quaternion.py, scene/rotation_keys.py).
QUATERNION_KEYS = {
    "Flip the sign of every quaternion rotation key that lies in the opposite hemisphere "
    "of the previous one, so the interpolation never spins the long way (the pose at each "
    "key stays)":
        "Obrátit znaménko každého klíče rotace kvaternionem, který leží v opačné polokouli "
        "než předchozí, aby se interpolace nikdy netočila delší cestou (póza v klíčích "
        "zůstává)",
    "Flipped {flips} quaternion key(s) on {objects} object(s); the other keys were "
    "continuous already":
        "Obráceno klíčů kvaternionu: {flips} na objektech: {objects}; ostatní klíče už "
        "byly spojité",
    "None of the selected objects has quaternion rotation keys":
        "Žádný z vybraných objektů nemá klíče rotace kvaternionem",
    "Select at least one (editable) object with quaternion keys":
        "Vyberte alespoň jeden (upravitelný) objekt s klíči kvaternionu",
    "Interpolation": "Interpolace",
    "How to interpolate the orientations": "Jak interpolovat orientace",
    "From the current orientation to the target, along the shortest great arc":
        "Ze současné orientace do cílové po nejkratším oblouku hlavní kružnice",
    "Through the object's rotation keys between the start and end frames (Shoemake's "
    "spherical quadrangle interpolation: smooth angular velocity at every key)":
        "Přes klíče rotace objektu mezi počátečním a koncovým snímkem (Shoemakova sférická "
        "čtyřúhelníková interpolace: hladká úhlová rychlost v každém klíči)",
    "Keyed {name} from frame {start} to {end} ({count} keys, {removed} old keys "
    "replaced); largest deviation from squad {deviation:.4g}° at frame {frame:.4g}":
        "Klíče pro {name} od snímku {start} do {end} (klíčů: {count}, nahrazeno starých: "
        "{removed}); největší odchylka od squadu {deviation:.4g}° ve snímku {frame:.4g}",
    "Squad interpolates between rotation keys: key at least 2 orientations between "
    "frames {start} and {end} first ({count} keyed there)":
        "Squad interpoluje mezi klíči rotace: nejprve zaklíčujte alespoň 2 orientace mezi "
        "snímky {start} a {end} (zaklíčováno tam: {count})",
    "Squad needs at least 2 keys; got {count}":
        "Squad potřebuje alespoň 2 klíče; zadáno: {count}",
}

MESH_RAYS = {
    # Panel, settings and results.
    "Rays from Mesh": "Paprsky ze sítě",
    "Cast rays from the active mesh's vertices or faces into hit attributes.":
        "Vrhat paprsky z vrcholů nebo stěn aktivní sítě a zásahy uložit do atributů.",
    "Cast a ray from every selected vertex or face centre of the active mesh against the "
    "analytic surfaces, and store the hits as attributes (cg_hit_distance, cg_hit_point, "
    "cg_hit_normal, cg_hit_index)":
        "Vrhnout paprsek z každého vybraného vrcholu nebo středu stěny aktivní sítě na "
        "analytické plochy a zásahy uložit jako atributy (cg_hit_distance, cg_hit_point, "
        "cg_hit_normal, cg_hit_index)",
    "Which elements cast a ray and carry the hit attributes":
        "Které prvky vrhají paprsek a nesou atributy zásahu",
    "Vertices": "Vrcholy",
    "One ray per vertex; the attributes go on the point domain":
        "Jeden paprsek z každého vrcholu; atributy patří doméně bodů",
    "One ray per face centre; the attributes go on the face domain":
        "Jeden paprsek ze středu každé stěny; atributy patří doméně stěn",
    "Along": "Podél",
    "The rays' direction": "Směr paprsků",
    "Normals": "Normál",
    "Along each vertex or face normal, in world space":
        "Podél normály každého vrcholu nebo stěny, ve světových souřadnicích",
    "Fixed Direction": "Pevného směru",
    "Every ray along the same world-space direction":
        "Všechny paprsky stejným směrem ve světových souřadnicích",
    "The world-space direction of every ray (with Along: Fixed Direction)":
        "Směr všech paprsků ve světových souřadnicích (při volbě Podél: Pevného směru)",
    "Cast from the selected vertices or faces only (the others get the miss values); off: "
    "from all of them":
        "Vrhat jen z vybraných vrcholů nebo stěn (ostatní dostanou hodnoty minutí); "
        "vypnuto: ze všech",
    "Last Cast": "Poslední vrh",
    "Rays": "Paprsky",
    "Rays cast": "Vržené paprsky",
    "Hits": "Zásahy",
    "Rays that hit a surface": "Paprsky, které zasáhly plochu",
    "The mesh cast from": "Síť, ze které se vrhalo",
    # Reports and errors.
    "Make a mesh object active": "Aktivujte objekt typu síť",
    "Use Object Mode or Edit Mode": "Použijte objektový nebo editační režim",
    'Cast {rays} rays from "{name}" ({domain}) in {seconds:.2f} s: {hits} hit; see the '
    "attributes cg_hit_distance, cg_hit_point, cg_hit_normal, cg_hit_index":
        "Vrženo paprsků z „{name}“ ({domain}): {rays} za {seconds:.2f} s, zásahů: {hits}; "
        "viz atributy cg_hit_distance, cg_hit_point, cg_hit_normal, cg_hit_index",
    'Make a mesh object active: rays start from its vertices or faces ("{name}" is no mesh)':
        "Aktivujte objekt typu síť: paprsky vycházejí z jeho vrcholů nebo stěn („{name}“ "
        "není síť)",
    'The mesh of "{name}" is linked from a library, so no attribute can be written on it; '
    "make it local first":
        "Síť objektu „{name}“ je připojena z knihovny, takže do ní nelze zapsat atributy; "
        "nejprve ji zlokalizujte",
    'The mesh "{name}" has no vertices to cast from': "Síť „{name}“ nemá vrcholy, ze kterých by se vrhalo",
    'The mesh "{name}" has no faces to cast from': "Síť „{name}“ nemá stěny, ze kterých by se vrhalo",
    'No vertex of "{name}" is selected: select some in Edit Mode, or turn off Selected Only':
        "V síti „{name}“ není vybrán žádný vrchol: vyberte některé v editačním režimu, nebo "
        "vypněte Jen vybrané",
    'No face of "{name}" is selected: select some in Edit Mode, or turn off Selected Only':
        "V síti „{name}“ není vybrána žádná stěna: vyberte některé v editačním režimu, nebo "
        "vypněte Jen vybrané",
    'The mesh "{name}" has a non-finite position (NaN or infinity) at vertex {index}; fix '
    "the mesh":
        "Síť „{name}“ má ve vrcholu {index} polohu s NaN nebo nekonečnem; opravte síť",
    'The mesh "{name}" has a non-finite position (NaN or infinity) at face {index}; fix the '
    "mesh":
        "Síť „{name}“ má ve stěně {index} polohu s NaN nebo nekonečnem; opravte síť",
    '"{name}" has a zero scale on some axis, so its normals have no direction in world '
    "space; give every axis a non-zero scale, or cast along a fixed direction":
        "„{name}“ má v některé ose nulové měřítko, takže jeho normály nemají ve světových "
        "souřadnicích směr; dejte všem osám nenulové měřítko, nebo vrhejte pevným směrem",
    'Vertex {index} of "{name}" has no normal ({count} in all): a loose vertex at the '
    "origin, or one whose faces all have zero area; cast along a fixed direction instead":
        "Vrchol {index} sítě „{name}“ nemá normálu (celkem takových: {count}): volný vrchol "
        "v počátku, nebo vrchol jen stěn s nulovým obsahem; vrhejte raději pevným směrem",
    'Face {index} of "{name}" has no normal ({count} in all); cast along a fixed direction '
    "instead":
        "Stěna {index} sítě „{name}“ nemá normálu (celkem takových: {count}); vrhejte raději "
        "pevným směrem",
    # The core's checks.
    "direction has zero length; give a non-zero vector":
        "směr má nulovou délku; zadejte nenulový vektor",
    "the object has a zero scale on some axis, so its normals have no direction in world "
    "space; give every axis a non-zero scale":
        "objekt má v některé ose nulové měřítko, takže jeho normály nemají ve světových "
        "souřadnicích směr; dejte všem osám nenulové měřítko",
    "{count} of the {total} elements have a zero normal (element {index} first: a degenerate "
    "face or a loose vertex); cast along a fixed direction instead":
        "{count} z {total} prvků má nulovou normálu (první je prvek {index}: degenerovaná "
        "stěna nebo volný vrchol); vrhejte raději pevným směrem",
}
RAY_QUERIES = {
    # All hits along the cast ray.
    "All Hits": "Všechny zásahy",
    "Find every hit along the ray, not only the nearest, and mark each with an arrow":
        "Najít každý zásah podél paprsku, nejen nejbližší, a každý označit šipkou",
    "Every hit of the last ray": "Všechny zásahy posledního paprsku",
    "The object hit": "Zasažený objekt",
    "Entering": "Vstup",
    "The ray enters the surface here (leaves it otherwise)":
        "Paprsek zde do plochy vstupuje (jinak z ní vystupuje)",
    "Enters": "Vstupuje",
    "Leaves": "Vystupuje",
    "More hits": "Další zásahy",
    # The render's light passes.
    "The scene's sun and point lights with hard shadows from occlusion rays (Lambert)":
        "Slunce a bodová světla scény s ostrými stíny z paprsků zastínění (Lambert)",
    "The share of cosine-weighted occlusion rays per pixel that escape (fixed seed)":
        "Podíl kosinově vážených paprsků zastínění pixelu, které uniknou (pevné semínko)",
    "AO Samples": "Vzorky AO",
    "Occlusion rays per pixel of the Ambient Occlusion pass":
        "Paprsky zastínění na pixel v průchodu Okolní zastínění",
    "AO Distance": "Vzdálenost AO",
    "Only surfaces closer than this occlude, in the Ambient Occlusion pass":
        "V průchodu Okolní zastínění zastiňují jen plochy bližší než tato vzdálenost",
    # Reports and errors.
    "The Shadow pass is lit by sun and point lights, and the scene has none that shines: add "
    "one (Add › Light › Sun), visible and with a strength above zero (spot and area lights "
    "are not used)":
        "Průchod Stíny osvětlují slunce a bodová světla a scéna žádné svítící nemá: přidejte "
        "je (Přidat › Světlo › Slunce), viditelné a se silou větší než nula (reflektory a "
        "plošná světla se nepoužívají)",
    'The sun "{name}" has a zero scale on Z, so it shines in no direction; give it a '
    "non-zero scale":
        "Slunce „{name}“ má v ose Z nulové měřítko, takže nesvítí žádným směrem; dejte mu "
        "nenulové měřítko",
    # The core's checks.
    "ambient occlusion needs at least 1 sample per point, not {samples}":
        "okolní zastínění potřebuje alespoň 1 vzorek na bod, ne {samples}",
    "direct light needs at least one sun or point light":
        "přímé světlo potřebuje alespoň jedno slunce nebo bodové světlo",
    "max_hits is {value}; give a whole number of hits >= 0, or None for all":
        "max_hits je {value}; zadejte celý počet zásahů >= 0, nebo None pro všechny",
    "the ray scene is closed; build a new RayScene to cast more rays":
        "scéna paprsků je zavřená; pro další paprsky vytvořte novou RayScene",
    "the ray scene is closed; a closed scene cannot be pickled":
        "scéna paprsků je zavřená; zavřenou scénu nelze serializovat (pickle)",
    "the ambient occlusion distance is {distance}; give a positive distance":
        "vzdálenost okolního zastínění je {distance}; zadejte kladnou vzdálenost",
}

# The closest points (ops/closest_points.py, scene/closest_points.py, geometry/point_queries.py).
CLOSEST_POINTS = {
    # Panel, settings and results.
    "Closest Points": "Nejbližší body",
    "Signed distances from the selected meshes and point clouds to the analytic surfaces.":
        "Znaménkové vzdálenosti vybraných sítí a mračen bodů od analytických ploch.",
    "Measure the signed distance from every vertex or face centre of the selected meshes "
    "(and every point of the selected point clouds) to the nearest analytic surface, and "
    "store it as attributes (cg_distance, cg_closest_point, cg_closest_normal, "
    "cg_closest_index, cg_inside)":
        "Změřit znaménkovou vzdálenost každého vrcholu nebo středu stěny vybraných sítí (a "
        "každého bodu vybraných mračen bodů) od nejbližší analytické plochy a uložit ji jako "
        "atributy (cg_distance, cg_closest_point, cg_closest_normal, cg_closest_index, "
        "cg_inside)",
    "Measure from every vertex; the attributes go on the point domain":
        "Měřit z každého vrcholu; atributy patří doméně bodů",
    "Measure from every face centre; the attributes go on the face domain":
        "Měřit ze středu každé stěny; atributy patří doméně stěn",
    "Which elements of the meshes are measured and carry the attributes (a point cloud's "
    "points always are)":
        "Které prvky sítí se měří a nesou atributy (body mračna bodů vždy)",
    "The first object measured": "První měřený objekt",
    "Objects measured": "Měřené objekty",
    "Objects": "Objekty",
    "Elements measured": "Měřené prvky",
    "Elements inside a closed surface": "Prvky uvnitř uzavřené plochy",
    "Smallest Distance": "Nejmenší vzdálenost",
    "The smallest signed distance": "Nejmenší znaménková vzdálenost",
    "Largest Distance": "Největší vzdálenost",
    "The largest signed distance": "Největší znaménková vzdálenost",
    "Last Query": "Poslední měření",
    # Reports and errors.
    "Select a mesh or a point cloud": "Vyberte síť nebo mračno bodů",
    "Left out {count} quadric(s) that have no closest points here (elliptic ones, clipped "
    "spheres, ellipsoids and hyperboloids): {names}":
        "Vynechané kvadriky (počet: {count}), které tu nejbližší body nemají (eliptické, "
        "oříznuté koule, elipsoidy a hyperboloidy): {names}",
    "No analytic surface to measure to besides the objects measured (elliptic quadrics and "
    "clipped spheres, ellipsoids and hyperboloids have no closest points here): add a "
    "sphere Empty, a quadric or a point cloud":
        "Kromě měřených objektů tu není žádná analytická plocha, ke které by se měřilo "
        "(eliptické kvadriky a oříznuté koule, elipsoidy a hyperboloidy tu nejbližší body "
        "nemají): přidejte kulový Empty, kvadriku nebo mračno bodů",
    "Measured {elements} elements of {count} object(s) ({domain}) in {seconds:.2f} s: "
    "{inside} inside, distances {nearest:.4g} to {farthest:.4g}; see the attributes "
    "cg_distance, cg_closest_point, cg_closest_normal, cg_closest_index, cg_inside":
        "Změřeno prvků: {elements} z objektů: {count} ({domain}) za {seconds:.2f} s: uvnitř "
        "{inside}, vzdálenosti od {nearest:.4g} do {farthest:.4g}; viz atributy "
        "cg_distance, cg_closest_point, cg_closest_normal, cg_closest_index, cg_inside",
    "Select a mesh or a point cloud: the distances are measured from its vertices, face "
    "centres or points":
        "Vyberte síť nebo mračno bodů: vzdálenosti se měří z jejich vrcholů, středů stěn "
        "nebo bodů",
    '"{name}" is neither a mesh nor a point cloud, so it has no points to measure from':
        "„{name}“ není síť ani mračno bodů, takže nemá body, ze kterých by se měřilo",
    'The data of "{name}" is linked from a library, so no attribute can be written on it; '
    "make it local first":
        "Data objektu „{name}“ jsou připojena z knihovny, takže do nich nelze zapsat "
        "atributy; nejprve je zlokalizujte",
    '"{name}" is in Edit Mode: switch to Object Mode first, so its edits are in the data '
    "that is measured":
        "„{name}“ je v editačním režimu: nejprve přepněte do objektového režimu, aby měřená "
        "data obsahovala jeho úpravy",
    'The mesh "{name}" has no vertices to measure from':
        "Síť „{name}“ nemá vrcholy, ze kterých by se měřilo",
    'The mesh "{name}" has no faces to measure from':
        "Síť „{name}“ nemá stěny, ze kterých by se měřilo",
    'The point cloud "{name}" has no points to measure from':
        "Mračno bodů „{name}“ nemá body, ze kterých by se měřilo",
    '"{name}" has a non-finite position (NaN or infinity, or beyond the range of numbers) '
    "at element {index}; fix its geometry":
        "„{name}“ má v prvku {index} polohu s NaN nebo nekonečnem (nebo mimo rozsah čísel); "
        "opravte jeho geometrii",
    # The core's checks.
    "closest points are not computed on general quadrics (quadric {index}): give it one of "
    "the canonical shapes":
        "nejbližší body se na obecných kvadrikách nepočítají (kvadrika {index}): dejte jí "
        "jeden z kanonických tvarů",
    "closest points are computed on quadrics of revolution only: quadric {index} is "
    "elliptic (its radii differ, or it is scaled unevenly or sheared)":
        "nejbližší body se počítají jen na rotačních kvadrikách: kvadrika {index} je "
        "eliptická (má různé poloměry, nestejné měřítko nebo zkosení)",
    "closest points are not computed on clipped spheres, ellipsoids and hyperboloids "
    "(quadric {index}); remove its height range":
        "nejbližší body se na oříznutých koulích, elipsoidech a hyperboloidech nepočítají "
        "(kvadrika {index}); odstraňte její rozsah výšky",
    "closest points are not computed on surfaces of kind {kind}":
        "nejbližší body se na plochách druhu {kind} nepočítají",
    "there is no surface to measure the distance to":
        "není tu žádná plocha, ke které by se měřila vzdálenost",
}

# The ray casting backend (native kernels or numpy).
BACKEND = {
    "Backend": "Výpočet",
    "The native library did not load; numpy runs": "Nativní knihovna se nenačetla; počítá numpy",
    "the native backend is not available on {platform}: {reason}":
        "nativní výpočet není na platformě {platform} k dispozici: {reason}",
    "{variable} must be native or numpy, not {value}":
        "{variable} musí být native nebo numpy, ne {value}",
}

# The "CG Analytic" render engine.
RENDER_ENGINE = {
    "Sampling": "Vzorkování",
    "Performance": "Výkon",
    "Blender's render data kept from one frame to the next.":
        "Data vykreslování Blenderu ponechaná z jednoho snímku do dalšího.",
    "The CG Analytic render engine's Combined pass: the scene's lights, world and surface "
    "colours, antialiased (Samples), as the Standard view shows it":
        "Průchod Kombinovaný vykreslovacího jádra CG Analytic: světla scény, svět a barvy "
        "ploch, vyhlazený (Vzorky), jak jej ukazuje pohled Standard",
    "Samples of the Combined pass and the world's occlusion.":
        "Vzorky průchodu Kombinovaný a zastínění světa.",
    "Samples": "Vzorky",
    "Antialiasing samples per pixel of the Combined pass (stratified, with a fixed seed); "
    "the data passes take the pixel centre":
        "Vzorky vyhlazování na pixel průchodu Kombinovaný (stratifikované, s pevným "
        "semínkem); datové průchody berou střed pixelu",
    "World Occlusion": "Zastínění světa",
    "Trace the world's light on surfaces with ambient occlusion rays (AO Samples, AO "
    "Distance); off, the world lights every surface whole":
        "Sledovat světlo světa na plochách paprsky okolního zastínění (Vzorky AO, Vzdálenost "
        "AO); vypnuto, svět osvětluje každou plochu celou",
    "Passes": "Průchody",
    "The passes the engine renders for the view layer.":
        "Průchody, které jádro vykresluje pro vrstvu pohledu.",
    "Light": "Světlo",
    "Analytic": "Analytické",
    "Levels": "Úrovně",
    "The sun and point lights on a white diffuse surface, with hard shadows":
        "Slunce a bodová světla na bílé difuzní ploše, s ostrými stíny",
    "Point Index": "Index bodu",
    "The point of a point cloud each pixel shows (-1 elsewhere)":
        "Bod mračna bodů, který pixel ukazuje (jinde -1)",
    "Surface Kind": "Druh plochy",
    "What each pixel shows: 0 nothing, 1 sphere, 2 ellipsoid, 3 quadric, 4 point of a point "
    "cloud":
        "Co pixel ukazuje: 0 nic, 1 kouli, 2 elipsoid, 3 kvadriku, 4 bod mračna bodů",
    "The render border is {blender} pixels in Blender and {ours} here; move the border a "
    "little":
        "Výřez vykreslení má v Blenderu {blender} pixelů a zde {ours}; výřez trochu posuňte",
    "{surfaces} analytic surfaces, {left_out} other objects left out":
        "{surfaces} analytických ploch, {left_out} jiných objektů vynecháno",
}
# fmt: on

MESSAGES = {
    **COMMON,
    **RAY_CASTING,
    **MESH_RAYS,
    **CLOSEST_POINTS,
    **RAY_QUERIES,
    **QUADRICS,
    **RENDER,
    **RENDER_ENGINE,
    **BARYCENTRIC,
    **QUATERNION,
    **LINE_FIT,
    **SHAPE_FIT,
    **QUATERNION_KEYS,
    **BACKEND,
}


def translations() -> dict[tuple[str, str], str]:
    """``{(context, English): Czech}`` for ``bpy.app.translations.register``."""
    labels = {(OPERATOR_CONTEXT, text): czech for text, czech in OPERATOR_LABELS.items()}
    messages = {(DEFAULT_CONTEXT, text): czech for text, czech in MESSAGES.items()}
    own = {(contexts.ADDON, text): czech for text, czech in ADDON_CONTEXT_MESSAGES.items()}
    return {**messages, **labels, **own}
