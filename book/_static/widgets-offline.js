// Loaded between RequireJS and the ipywidgets HTML manager (see _config.yml, nb_ipywidgets_js).
(function () {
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
