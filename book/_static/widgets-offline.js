// Loaded between RequireJS and the ipywidgets HTML manager (see _config.yml, nb_ipywidgets_js).
(function () {
  // 0. The theme's Font Awesome 6 script turns every <i class="fa ..."> into an <svg>,
  //    also inside the widgets, which render after the page has loaded. The widgets' Play
  //    button then finds no <i> to switch between play and pause ("TypeError ... setting
  //    'className'") and never starts. Let Font Awesome replace only the icons in the
  //    page as loaded (the theme's own, the animation players'); the widgets draw theirs
  //    with the Font Awesome 4 font their manager brings. Read by that script when it
  //    runs (it is deferred, so after this one).
  window.FontAwesomeConfig = Object.assign({ observeMutations: false }, window.FontAwesomeConfig);

  // 1. The widget manager finds its fonts beside the module that asks for them
  //    ("@jupyter-widgets/html-manager/dist/..." or "@jupyter-widgets/..."), which RequireJS
  //    would look for beside the page; they are in _static/vendor/html-manager.
  var here = document.currentScript.src;
  var manager = here.slice(0, here.lastIndexOf("/") + 1) + "vendor/html-manager";
  require.config({ paths: {
    "@jupyter-widgets/html-manager/dist": manager,
    "@jupyter-widgets": manager,
  } });

  // 2. The widgets typeset their labels with MathJax 2's MathJax.Hub.Queue; the book
  //    loads MathJax 3, which has no Hub. Give it one that calls MathJax 3.
  document.addEventListener("DOMContentLoaded", function () {
    var mj = window.MathJax;
    if (!mj || mj.Hub || !mj.startup) return;
    mj.Hub = {
      Queue: function (job) {
        var element = job && job[2];
        mj.startup.promise.then(function () {
          return element ? mj.typesetPromise([element]) : mj.typesetPromise();
        });
      },
    };
  });
})();
